// The compose reader on Docker Compose's own keys and on the x-rotamag extension (compose.h, docs/deploy.md):
// the shipped files are valid Docker Compose files that rotamag-bench still runs, so the reader must accept
// x-rotamag, stop_grace_period, depends_on's long form, merge keys and the container-only keys, and still
// reject what is unknown with file:line.
#include <gtest/gtest.h>

#include "rotamag/bench/compose.h"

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

TEST(ComposeExtensions, XRotamagCarriesReadyJobAndOptional) {
  const auto c = parseCompose(R"(
services:
  plant:
    command: [/bin/true]
    x-rotamag: { ready: { topic_health: true, timeout: 12, service: plant-sim } }
  camera:
    command: [/bin/true]
    x-rotamag: { ready: { delay: 0.5 }, optional: true }
  job:
    command: [/bin/true]
    depends_on: [plant, camera]
    x-rotamag: { job: true }
)",
                              kVars, "t.yaml");
  const ServiceSpec& p = *c.find("plant");
  EXPECT_TRUE(p.ready.topic_health);
  EXPECT_DOUBLE_EQ(p.ready.timeout, 12);
  EXPECT_EQ(p.ready.health_name, "plant-sim");
  EXPECT_FALSE(p.job);
  EXPECT_FALSE(p.optional);
  const ServiceSpec& cam = *c.find("camera");
  EXPECT_FALSE(cam.ready.topic_health);
  EXPECT_DOUBLE_EQ(cam.ready.delay, 0.5);
  EXPECT_TRUE(cam.optional);
  EXPECT_TRUE(c.find("job")->job);
}

TEST(ComposeExtensions, XRotamagIsCheckedLikeTheRest) {
  // A misspelt bench setting inside the extension is an error with its line, not a silently ignored key.
  std::string e = errorOf("services:\n  a:\n    command: [x]\n    x-rotamag:\n      jb: true\n");
  EXPECT_NE(e.find("t.yaml:5"), std::string::npos) << e;
  EXPECT_NE(e.find("services.a.x-rotamag"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'jb'"), std::string::npos) << e;
  e = errorOf("services:\n  a:\n    command: [x]\n    x-rotamag: { ready: { topic_heath: true } }\n");
  EXPECT_NE(e.find("services.a.x-rotamag.ready"), std::string::npos) << e;
  EXPECT_NE(e.find("'topic_heath'"), std::string::npos) << e;
  e = errorOf("services:\n  a: {command: [x], x-rotamag: {job: maybe}}\n");
  EXPECT_NE(e.find("x-rotamag.job: must be true or false"), std::string::npos) << e;
  e = errorOf("services:\n  a: {command: [x], x-rotamag: {job: true, optional: true}}\n");
  EXPECT_NE(e.find("a job cannot be optional"), std::string::npos) << e;
  e = errorOf("services:\n  a: {command: [x], x-rotamag: [job]}\n");
  EXPECT_NE(e.find("services.a.x-rotamag: must be a mapping"), std::string::npos) << e;
  // Other x- fields stay free-form (compose extensions of anyone's).
  EXPECT_EQ(errorOf("services:\n  a: {command: [x], x-lab: {anything: [1, 2]}}\n"), "");
}

TEST(ComposeExtensions, OneSettingInOnePlaceOnly) {
  // The older top-level shorthand (native only) and x-rotamag may not both set the same thing.
  std::string e = errorOf("services:\n  a:\n    command: [x]\n    job: true\n    x-rotamag: {job: true}\n");
  EXPECT_NE(e.find("t.yaml:4"), std::string::npos) << e;
  EXPECT_NE(e.find("services.a.job: given both here and in x-rotamag"), std::string::npos) << e;
  e = errorOf("services:\n  a: {command: [x], stop_timeout: 3, stop_grace_period: 3s}\n");
  EXPECT_NE(e.find("keep stop_grace_period"), std::string::npos) << e;
  // The shorthand alone still works (older native-only files).
  const auto c = parseCompose("services:\n  a: {command: [x], job: true, stop_timeout: 3}\n", kVars);
  EXPECT_TRUE(c.find("a")->job);
  EXPECT_DOUBLE_EQ(c.find("a")->stop_timeout, 3);
}

TEST(ComposeExtensions, StopGracePeriodIsAComposeDuration) {
  EXPECT_DOUBLE_EQ(parseComposeDuration("15s"), 15);
  EXPECT_DOUBLE_EQ(parseComposeDuration("1m30s"), 90);
  EXPECT_DOUBLE_EQ(parseComposeDuration("1.5s"), 1.5);
  EXPECT_DOUBLE_EQ(parseComposeDuration("500ms"), 0.5);
  EXPECT_DOUBLE_EQ(parseComposeDuration("2h"), 7200);
  EXPECT_DOUBLE_EQ(parseComposeDuration("1h2m3s4ms5us"), 3723.004005);
  for (const char* bad : {"", "15", "s", "15 s", "1s1m", "1s2s", "1.2.3s", "5d", "-1s", ".s"}) {
    EXPECT_THROW(parseComposeDuration(bad), std::invalid_argument) << "'" << bad << "'";
  }
  const auto c = parseCompose("services:\n  a: {command: [x], stop_grace_period: 1m30s}\n  b: {command: [x]}\n", kVars);
  EXPECT_DOUBLE_EQ(c.find("a")->stop_timeout, 90);
  EXPECT_DOUBLE_EQ(c.find("b")->stop_timeout, 5.0);  // the default
  // Docker Compose wants a string: a bare number there is an error in both runners.
  std::string e = errorOf("services:\n  a:\n    command: [x]\n    stop_grace_period: 15\n");
  EXPECT_NE(e.find("t.yaml:4"), std::string::npos) << e;
  EXPECT_NE(e.find("services.a.stop_grace_period: '15' is not a compose duration"), std::string::npos) << e;
}

TEST(ComposeExtensions, DependsOnLongForm) {
  const auto c = parseCompose(R"(
services:
  a: {command: [x]}
  b: {command: [x]}
  c:
    command: [x]
    depends_on: { a: { condition: service_started }, b: { condition: service_healthy } }
)",
                              kVars);
  EXPECT_EQ(c.find("c")->depends_on, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(startOrder(c), (std::vector<std::string>{"a", "b", "c"}));
  std::string e = errorOf("services:\n  a: {command: [x]}\n  c:\n    command: [x]\n    depends_on:\n"
                          "      a: {condition: service_completed_successfully}\n");
  EXPECT_NE(e.find("t.yaml:6"), std::string::npos) << e;
  EXPECT_NE(e.find("services.c.depends_on.a.condition"), std::string::npos) << e;
  EXPECT_NE(e.find("service_completed_successfully"), std::string::npos) << e;
  e = errorOf("services:\n  a: {command: [x]}\n  c: {command: [x], depends_on: {a: {conditon: service_started}}}\n");
  EXPECT_NE(e.find("unknown key 'conditon'"), std::string::npos) << e;
  e = errorOf("services:\n  c: {command: [x], depends_on: {ghost: {condition: service_started}}}\n");
  EXPECT_NE(e.find("unknown service 'ghost'"), std::string::npos) << e;
}

TEST(ComposeExtensions, ContainerKeysAreAcceptedAndTypeChecked) {
  const auto c = parseCompose(R"(
services:
  a:
    image: rotamag-bench
    build: { context: .., dockerfile: deploy/Dockerfile }
    network_mode: host
    ipc: host
    pid: host
    volumes: ["/tmp/out:/tmp/out"]
    command: [x]
  b: { build: ., command: [x] }
)",
                              kVars);
  EXPECT_EQ(c.find("a")->command, std::vector<std::string>{"x"});  // natively ignored
  EXPECT_NE(errorOf("services:\n  a: {command: [x], volumes: /tmp/out}\n").find("services.a.volumes: must be a list"),
            std::string::npos);
  EXPECT_NE(errorOf("services:\n  a: {command: [x], ipc: [host]}\n").find("services.a.ipc: must be a string"),
            std::string::npos);
  const std::string e = errorOf("services:\n  a: {command: [x], build: {context: ., dockerfle: D}}\n");
  EXPECT_NE(e.find("services.a.build"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'dockerfle'"), std::string::npos) << e;
  // A compose key this reader does not know (and rotamag-bench could not honour) is still an error.
  EXPECT_NE(errorOf("services:\n  a: {command: [x], restart: always}\n").find("unknown key 'restart'"), std::string::npos);
}

TEST(ComposeExtensions, MergeKeysShareAnAnchoredBlock) {
  const auto c = parseCompose(R"(
x-common: &common
  network_mode: host
  environment: { DOMAIN: "7", OUT: "${ROTAMAG_OUT}" }
  x-rotamag: { ready: { delay: 1 } }
x-more: &more
  environment: { DOMAIN: "8" }
  stop_grace_period: 2s
services:
  a:
    <<: *common
    command: [x]
  b:
    <<: [*more, *common]
    command: [y]
    x-rotamag: { job: true }
)",
                              kVars);
  const ServiceSpec& a = *c.find("a");
  EXPECT_EQ(a.environment.at("DOMAIN"), "7");
  EXPECT_EQ(a.environment.at("OUT"), "/tmp/out");
  EXPECT_DOUBLE_EQ(a.ready.delay, 1);
  // b's own x-rotamag replaces the merged one (shallow merge, as Docker Compose does); the first merged
  // mapping wins over the later one.
  const ServiceSpec& b = *c.find("b");
  EXPECT_TRUE(b.job);
  EXPECT_DOUBLE_EQ(b.ready.delay, 0);
  EXPECT_EQ(b.environment.at("DOMAIN"), "8");
  EXPECT_EQ(b.environment.count("OUT"), 0u);
  EXPECT_DOUBLE_EQ(b.stop_timeout, 2);
  // An unknown key arriving through a merge is still an error naming the anchored line.
  const std::string e = errorOf("x-c: &c\n  comand: [x]\nservices:\n  a:\n    <<: *c\n    command: [x]\n");
  EXPECT_NE(e.find("t.yaml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'comand'"), std::string::npos) << e;
  EXPECT_NE(errorOf("services:\n  a: {<<: 3, command: [x]}\n").find("merge key takes a mapping"), std::string::npos);
}
