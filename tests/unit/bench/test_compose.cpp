// Compose parsing, validation and start order (services/bench/rotamag/bench/compose.h).
#include <cstdlib>

#include <gtest/gtest.h>

#include "rotamag/bench/compose.h"
#include "rotamag/bench/expand.h"

using namespace rotamag::bench;

namespace {

const std::map<std::string, std::string> kVars = {{"ROTAMAG_BIN", "/opt/bin"}, {"ROTAMAG_OUT", "/tmp/out"}};

std::string errorOf(const std::string& yaml) {
  try {
    parseCompose(yaml, kVars, "t.yaml");
  } catch (const ComposeError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Expand, VariablesDefaultsAndEscapes) {
  const VariableLookup lookup = [](const std::string& n) -> std::optional<std::string> {
    if (n == "A") return std::string("alpha");
    if (n == "EMPTY") return std::string();
    return std::nullopt;
  };
  EXPECT_EQ(expandVariables("${A}/x/${A}", lookup, "w"), "alpha/x/alpha");
  EXPECT_EQ(expandVariables("${MISSING:-def}", lookup, "w"), "def");
  EXPECT_EQ(expandVariables("${EMPTY:-def}", lookup, "w"), "def");
  EXPECT_EQ(expandVariables("cost $$5 and $HOME", lookup, "w"), "cost $5 and $HOME");
  EXPECT_THROW(expandVariables("${MISSING}", lookup, "w"), ExpandError);
  EXPECT_THROW(expandVariables("${A", lookup, "w"), ExpandError);
  EXPECT_THROW(expandVariables("${1bad}", lookup, "w"), ExpandError);
}

TEST(Compose, ParsesServicesWithExpansionFromVariablesAndEnvironment) {
  ::setenv("ROTAMAG_TEST_COMPOSE_VAR", "from-env", 1);
  const auto c = parseCompose(R"(
services:
  plant:
    command: ["${ROTAMAG_BIN}/rotamag-plant-sim", "--config", "${ROTAMAG_TEST_COMPOSE_VAR}/plant.yaml"]
    environment: { SOME_VAR: value, OUT: "${ROTAMAG_OUT}" }
    depends_on: []
    ready: { topic_health: true, timeout: 12 }
  scenario:
    command: [/bin/true]
    environment: ["A=1", "B=x=y"]
    depends_on: [plant]
    ready: { delay: 0.5 }
    job: true
    stop_timeout: 2
)",
                              kVars, "t.yaml");
  ASSERT_EQ(c.services.size(), 2u);
  const ServiceSpec& p = c.services[0];
  EXPECT_EQ(p.name, "plant");
  EXPECT_EQ(p.command, (std::vector<std::string>{"/opt/bin/rotamag-plant-sim", "--config", "from-env/plant.yaml"}));
  EXPECT_EQ(p.environment.at("SOME_VAR"), "value");
  EXPECT_EQ(p.environment.at("OUT"), "/tmp/out");
  EXPECT_TRUE(p.ready.topic_health);
  EXPECT_DOUBLE_EQ(p.ready.timeout, 12);
  EXPECT_FALSE(p.job);
  EXPECT_DOUBLE_EQ(p.stop_timeout, 5.0);  // default
  const ServiceSpec& s = c.services[1];
  EXPECT_TRUE(s.job);
  EXPECT_FALSE(s.ready.topic_health);
  EXPECT_DOUBLE_EQ(s.ready.delay, 0.5);
  EXPECT_DOUBLE_EQ(s.stop_timeout, 2);
  EXPECT_EQ(s.environment.at("A"), "1");
  EXPECT_EQ(s.environment.at("B"), "x=y");
  EXPECT_EQ(s.depends_on, std::vector<std::string>{"plant"});
}

TEST(Compose, UnknownKeysAreRejectedWithTheirPlace) {
  std::string e = errorOf("services:\n  a:\n    comand: [x]\n");
  EXPECT_NE(e.find("t.yaml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("services.a"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'comand'"), std::string::npos) << e;

  e = errorOf("services:\n  a:\n    command: [x]\n    ready: { topic_heath: true }\n");
  EXPECT_NE(e.find("services.a.ready"), std::string::npos) << e;
  EXPECT_NE(e.find("'topic_heath'"), std::string::npos) << e;

  e = errorOf("servics:\n  a: {command: [x]}\n");
  EXPECT_NE(e.find("unknown key 'servics'"), std::string::npos) << e;

  // compose extension fields are allowed
  EXPECT_EQ(errorOf("x-common: {a: 1}\nservices:\n  a: {command: [x], x-note: hi}\n"), "");
}

TEST(Compose, MissingOrMalformedCommand) {
  EXPECT_NE(errorOf("services:\n  a:\n    depends_on: []\n").find("missing 'command'"), std::string::npos);
  EXPECT_NE(errorOf("services:\n  a:\n    command: []\n").find("non-empty list"), std::string::npos);
  EXPECT_NE(errorOf("services:\n  a:\n    command: \"echo hi\"\n").find("non-empty list"), std::string::npos);
  EXPECT_NE(errorOf("services:\n  a:\n    command: [\"${NOPE_NOT_SET_ANYWHERE}\"]\n").find("${NOPE_NOT_SET_ANYWHERE} is not defined"),
            std::string::npos);
  EXPECT_NE(errorOf("services:\n  a: {command: [x], job: maybe}\n").find("true or false"), std::string::npos);
  EXPECT_NE(errorOf("services:\n  a: {command: [x], ready: {delay: -1}}\n").find("must be >="), std::string::npos);
  EXPECT_NE(errorOf("services: {}\n").find("non-empty"), std::string::npos);
  EXPECT_NE(errorOf("services:\n  a: {command: [x]\n").find("not valid YAML"), std::string::npos);
}

TEST(Compose, DependencyErrors) {
  std::string e = errorOf("services:\n  a: {command: [x], depends_on: [b]}\n  b: {command: [x], depends_on: [c]}\n"
                          "  c: {command: [x], depends_on: [a]}\n");
  EXPECT_NE(e.find("dependency cycle"), std::string::npos) << e;
  EXPECT_NE(e.find("a -> b -> c -> a"), std::string::npos) << e;
  e = errorOf("services:\n  a: {command: [x], depends_on: [ghost]}\n");
  EXPECT_NE(e.find("unknown service 'ghost'"), std::string::npos) << e;
  e = errorOf("services:\n  a: {command: [x], depends_on: [a]}\n");
  EXPECT_NE(e.find("itself"), std::string::npos) << e;
}

TEST(Compose, StartOrderPutsDependenciesFirstAndKeepsFileOrder) {
  // Declared in an order opposite to the dependencies, with a diamond.
  const auto c = parseCompose(R"(
services:
  job: {command: [x], depends_on: [planner, camera], job: true}
  planner: {command: [x], depends_on: [drive]}
  camera: {command: [x], depends_on: [plant]}
  drive: {command: [x], depends_on: [plant]}
  plant: {command: [x]}
  lonely: {command: [x]}
)",
                              kVars);
  const auto order = startOrder(c);
  EXPECT_EQ(order, (std::vector<std::string>{"plant", "drive", "planner", "camera", "job", "lonely"}));
}

TEST(Compose, OptionalServices) {
  const auto c = parseCompose("services:\n  a: {command: [x], optional: true}\n  b: {command: [x]}\n", kVars);
  EXPECT_TRUE(c.find("a")->optional);
  EXPECT_FALSE(c.find("b")->optional);
  std::string e;
  try {
    parseCompose("services:\n  a: {command: [x], optional: true, job: true}\n", kVars, "t.yaml");
  } catch (const ComposeError& x) {
    e = x.what();
  }
  EXPECT_NE(e.find("a job cannot be optional"), std::string::npos) << e;
}

TEST(Compose, ShippedBenchFileIsValid) {
  std::map<std::string, std::string> vars = kVars;
  vars["ROTAMAG_CONFIG"] = "/cfg";
  vars["ROTAMAG_SOURCE"] = ROTAMAG_BENCH_SOURCE_DIR;
  vars["ROTAMAG_PLANT_CONFIG"] = "/out/plant.yaml";
  const auto c = loadCompose(std::string(ROTAMAG_BENCH_SOURCE_DIR) + "/deploy/bench.compose.yaml", vars);
  EXPECT_EQ(startOrder(c), (std::vector<std::string>{"plant", "coil-drive", "localization", "field-planner", "scenario"}));
  ASSERT_NE(c.find("scenario"), nullptr);
  EXPECT_TRUE(c.find("scenario")->job);
  EXPECT_EQ(c.find("plant")->command[0], "/opt/bin/rotamag-plant-sim");
  EXPECT_EQ(c.find("plant")->command[2], "/out/plant.yaml");
  EXPECT_TRUE(c.find("plant")->ready.topic_health);
  ASSERT_NE(c.find("localization"), nullptr);
  EXPECT_EQ(c.find("localization")->command[2], "/cfg/localization.yaml");
  EXPECT_TRUE(c.find("localization")->optional);
  EXPECT_EQ(c.find("localization")->depends_on, std::vector<std::string>{"plant"});
  // Compose keys: stop_grace_period 15s; the shared environment (a merge key) expands to the launcher's values,
  // not to the container defaults.
  EXPECT_DOUBLE_EQ(c.find("scenario")->stop_timeout, 15);
  EXPECT_DOUBLE_EQ(c.find("plant")->stop_timeout, 5);
  for (const auto& s : c.services) {
    EXPECT_EQ(s.environment.at("ROTAMAG_OUT"), "/tmp/out") << s.name;
    EXPECT_EQ(s.environment.at("ROTAMAG_CONFIG_DIR"), "/cfg") << s.name;
    EXPECT_EQ(s.environment.at("ROTAMAG_PLANT_CONFIG"), "/out/plant.yaml") << s.name;
  }
}
