// The shared YAML reader (rotamag/config/yaml_reader.h): messages name file:line and the key path; unknown keys,
// bad types and out-of-range values are rejected; optional keys fall back only when absent or null.
#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <unistd.h>

#include "rotamag/config/yaml_reader.h"

namespace rotamag {
namespace {

// The ConfigError message of `f`, or "" when it does not throw one.
std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

const YamlReader r("cfg.yaml");

// Line 1 is "top:", so the value of top.<key> given on line 2 is reported as cfg.yaml:2.
YAML::Node section(const std::string& line2) { return YAML::Load("top:\n  " + line2 + "\n")["top"]; }

TEST(YamlReader, MessageNamesFileLineKeyAndReason) {
  const YAML::Node doc = YAML::Load("a: 1\nlimits:\n  max_speed: fast\n");
  EXPECT_EQ(errorOf([&] { r.number(doc["limits"], "limits", "max_speed", 1.0); }),
            "cfg.yaml:3: limits.max_speed: must be a number (got 'fast')");
  EXPECT_EQ(errorOf([&] { r.positive(section("x: .nan"), "top", "x", 1.0); }),
            "cfg.yaml:2: top.x: must be finite (got '.nan')");
}

TEST(YamlReader, UnknownKeyIsNamedWithTheAllowedOnes) {
  const YAML::Node n = section("max_sped: 1");
  EXPECT_EQ(errorOf([&] { r.onlyKeys(n, "top", {"max_speed", "max_acceleration"}); }),
            "cfg.yaml:2: top.max_sped: unknown key (allowed: max_speed, max_acceleration)");
  EXPECT_EQ(errorOf([&] { r.onlyKeys(n, "top", {"max_sped"}); }), "");
  // A list where a map belongs is an error, not an empty map.
  EXPECT_EQ(errorOf([&] { r.onlyKeys(YAML::Load("[1, 2]"), "", {"a"}); }), "cfg.yaml:1: (top level): must be a map");
}

TEST(YamlReader, MissingRequiredKey) {
  const YAML::Node n = section("radius: 1");
  EXPECT_EQ(errorOf([&] { r.requiredPositive(n, "top", "turns"); }), "cfg.yaml:2: top.turns: missing required key");
  EXPECT_EQ(errorOf([&] { r.requiredNumber(section("turns: ~"), "top", "turns"); }),
            "cfg.yaml:2: top.turns: missing required key");  // null counts as missing
  EXPECT_DOUBLE_EQ(r.requiredPositive(n, "top", "radius"), 1.0);
}

TEST(YamlReader, RangeChecks) {
  EXPECT_EQ(errorOf([&] { r.number(section("gain: 2.5"), "top", "gain", 0.5, 0.0, 1.0); }),
            "cfg.yaml:2: top.gain: value 2.5 outside [0, 1]");
  EXPECT_DOUBLE_EQ(r.number(section("gain: 1"), "top", "gain", 0.5, 0.0, 1.0), 1.0);  // closed range
  EXPECT_EQ(errorOf([&] { r.integer(section("width: 8"), "top", "width", 640, 16, 8192); }),
            "cfg.yaml:2: top.width: value 8 outside [16, 8192]");
  EXPECT_EQ(errorOf([&] { r.integer(section("width: 16.5"), "top", "width", 640, 16, 8192); }),
            "cfg.yaml:2: top.width: must be an integer (got '16.5')");
  EXPECT_EQ(r.integer(section("width: 1e3"), "top", "width", 640, 16, 8192), 1000);
  EXPECT_EQ(r.integer(section("width: 0x20"), "top", "width", 640, 16, 8192), 32);
  EXPECT_NE(errorOf([&] { r.integer(section("n: 3000000000"), "top", "n", 0); }).find("must be an integer"),
            std::string::npos);
  EXPECT_EQ(errorOf([&] { r.positive(section("rate: 0"), "top", "rate", 1.0); }),
            "cfg.yaml:2: top.rate: must be > 0 (got 0)");
  EXPECT_EQ(errorOf([&] { r.requiredPositive(section("rate: -3"), "top", "rate"); }),
            "cfg.yaml:2: top.rate: must be > 0 (got -3)");
}

TEST(YamlReader, OptionalKeysFallBackOnlyWhenAbsentOrNull) {
  const YAML::Node n = YAML::Load("rate: 50\nnothing: ~\nflag: false\nname: cam\nv: [1, 2, 3]\nch: [4, 5, 6]\n");
  EXPECT_DOUBLE_EQ(r.number(n, "", "rate", 7.0), 50.0);
  EXPECT_DOUBLE_EQ(r.number(n, "", "absent", 7.0), 7.0);
  EXPECT_DOUBLE_EQ(r.number(n, "", "nothing", 7.0), 7.0);
  EXPECT_DOUBLE_EQ(r.number(n, "", "absent", 99.0, 0.0, 1.0), 99.0);  // the fallback is the caller's, unchecked
  EXPECT_DOUBLE_EQ(r.positive(n, "", "absent", 3.0), 3.0);
  EXPECT_EQ(r.integer(n, "", "absent", -1), -1);
  EXPECT_FALSE(r.boolean(n, "", "flag", true));
  EXPECT_TRUE(r.boolean(n, "", "absent", true));
  EXPECT_EQ(r.string(n, "", "name", "x"), "cam");
  EXPECT_EQ(r.string(n, "", "absent", "x"), "x");
  EXPECT_EQ(r.vec3(n, "", "v", Vec3::Zero()), Vec3(1, 2, 3));
  EXPECT_EQ(r.vec3(n, "", "absent", Vec3(0, 0, 9)), Vec3(0, 0, 9));
  EXPECT_EQ(r.list(n, "", "ch", std::array<int, 3>{0, 1, 2}), (std::array<int, 3>{4, 5, 6}));
  EXPECT_EQ(r.list(n, "", "absent", std::array<int, 3>{0, 1, 2}), (std::array<int, 3>{0, 1, 2}));
  // An absent section: every key of it takes its fallback.
  EXPECT_DOUBLE_EQ(r.positive(n["no_section"], "no_section", "kp", 0.25), 0.25);
  EXPECT_FALSE(r.has(n["no_section"], "kp"));
}

TEST(YamlReader, WrongTypesAreNamed) {
  EXPECT_EQ(errorOf([&] { r.boolean(section("on: maybe"), "top", "on", false); }),
            "cfg.yaml:2: top.on: must be true or false (got 'maybe')");
  EXPECT_EQ(errorOf([&] { r.string(section("name: [a]"), "top", "name", ""); }),
            "cfg.yaml:2: top.name: must be a string");
  EXPECT_EQ(errorOf([&] { r.requiredNonEmptyString(section("name: ''"), "top", "name"); }),
            "cfg.yaml:2: top.name: must be a non-empty string");
  EXPECT_EQ(r.requiredString(section("name: ''"), "top", "name"), "");
  EXPECT_EQ(errorOf([&] { r.list(section("ch: [1, 2]"), "top", "ch", std::array<int, 3>{}); }),
            "cfg.yaml:2: top.ch: must be a list of 3 numbers");
  EXPECT_EQ(errorOf([&] { r.requiredNumbers(section("k: [1, x]"), "top", "k", 2); }),
            "cfg.yaml:2: top.k[1]: must be a number (got 'x')");
}

class TempDir {
 public:
  TempDir() : dir_(std::filesystem::temp_directory_path() / ("rotamag_yaml_reader_" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(dir_);
  }
  ~TempDir() { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) const {
    const std::string p = (dir_ / name).string();
    std::ofstream(p) << text;
    return p;
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

 private:
  std::filesystem::path dir_;
};

TEST(YamlReader, LoadYamlFileNamesFileAndLine) {
  const TempDir d;
  EXPECT_EQ(errorOf([&] { loadYamlFile(d.path("absent.yaml")); }), d.path("absent.yaml") + ": cannot open file");
  const std::string bad = d.write("bad.yaml", "a: 1\nb: [1, 2\n");
  const std::string e = errorOf([&] { loadYamlFile(bad); });
  EXPECT_EQ(e.rfind(bad + ":", 0), 0u) << e;
  EXPECT_NE(e.find("YAML syntax error"), std::string::npos) << e;
  EXPECT_DOUBLE_EQ(loadYamlFile(d.write("ok.yaml", "a: 2.5\n"))["a"].as<double>(), 2.5);
}

TEST(YamlReader, ResolveRelative) {
  EXPECT_EQ(resolveRelative("/etc/rotamag/plant.yaml", "coils.yaml"), "/etc/rotamag/coils.yaml");
  EXPECT_EQ(resolveRelative("/etc/rotamag/plant.yaml", "../devices/d1.yaml"), "/etc/devices/d1.yaml");
  EXPECT_EQ(resolveRelative("/etc/rotamag/plant.yaml", "/abs/c.yaml"), "/abs/c.yaml");
  EXPECT_EQ(resolveRelative("plant.yaml", "coils.yaml"), "coils.yaml");
  EXPECT_EQ(resolveRelative("/etc/rotamag/plant.yaml", ""), "");
}

}  // namespace
}  // namespace rotamag
