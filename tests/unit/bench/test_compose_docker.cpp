// One file, two runners (docs/deploy.md): `docker-compose config` (Debian's docker-compose 1.29, which needs no
// container engine) validates deploy/bench.compose.yaml and deploy/bench_magnet.compose.yaml, and its resolved
// configuration equals what rotamag-bench's reader makes of the same file with the same variables: the argv,
// the dependencies, the environment and the stop grace of every service, and the x-rotamag settings. Skips,
// saying so, when docker-compose is not installed (deploy/setup.sh installs it).
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "rotamag/bench/compose.h"

using namespace rotamag::bench;

namespace {

struct ComposeRun {
  int code = -1;
  std::string out, err;
};

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs `docker-compose -f FILE config` with exactly `vars` as its ROTAMAG_ variables (the test's own
// environment's ROTAMAG_ variables removed, so ctest's ROTAMAG_DOMAIN_ID cannot leak in).
ComposeRun composeConfig(const std::string& file, const std::map<std::string, std::string>& vars) {
  std::string cmd = "env";
  for (char** e = environ; *e; ++e) {
    const std::string kv = *e;
    if (kv.rfind("ROTAMAG_", 0) == 0) cmd += " -u " + kv.substr(0, kv.find('='));
  }
  for (const auto& [k, v] : vars) cmd += " " + k + "=" + quoted(v);
  const std::string err_file = ::testing::TempDir() + "/compose_config_" + std::to_string(::getpid()) + ".err";
  cmd += " docker-compose -f " + quoted(file) + " config 2>" + quoted(err_file);
  ComposeRun r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = ::pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::ifstream in(err_file);
  std::stringstream e;
  e << in.rdbuf();
  r.err = e.str();
  std::remove(err_file.c_str());
  return r;
}

bool haveDockerCompose() { return std::system("command -v docker-compose >/dev/null 2>&1") == 0; }

std::string engineNote() {
  const bool engine = std::system("command -v docker >/dev/null 2>&1 && timeout 10 docker info >/dev/null 2>&1") == 0;
  return engine ? "a container engine answers `docker info` here: run the file for real with `docker compose -f "
                  "deploy/bench.compose.yaml up` (docs/deploy.md); this test only validates it"
                : "no container engine runs on this machine (`docker info` fails): the file was validated by "
                  "docker-compose, not run in containers (docs/deploy.md gives the commands for a lab that has one)";
}

std::string file(const char* name) { return std::string(ROTAMAG_BENCH_SOURCE_DIR) + "/deploy/" + name; }

// The resolved Docker Compose service against the native reader's.
void expectSameService(const ServiceSpec& native, const YAML::Node& docker, const std::string& out_dir) {
  SCOPED_TRACE("service " + native.name);
  ASSERT_TRUE(docker.IsMap());
  std::vector<std::string> command;
  for (const auto& a : docker["command"]) command.push_back(a.as<std::string>());
  EXPECT_EQ(command, native.command);

  std::vector<std::string> deps;
  if (docker["depends_on"]) {
    for (const auto& kv : docker["depends_on"]) {
      deps.push_back(kv.first.as<std::string>());
      EXPECT_EQ(kv.second["condition"].as<std::string>(), "service_started");
    }
  }
  std::vector<std::string> native_deps = native.depends_on;
  std::sort(native_deps.begin(), native_deps.end());
  std::sort(deps.begin(), deps.end());
  EXPECT_EQ(deps, native_deps);

  std::map<std::string, std::string> env;
  for (const auto& kv : docker["environment"]) env[kv.first.as<std::string>()] = kv.second.as<std::string>();
  EXPECT_EQ(env, native.environment);

  const double grace = docker["stop_grace_period"] ? parseComposeDuration(docker["stop_grace_period"].as<std::string>()) : 5.0;
  EXPECT_DOUBLE_EQ(grace, native.stop_timeout);

  const YAML::Node x = docker["x-rotamag"];
  ASSERT_TRUE(x.IsMap()) << "x-rotamag survives docker-compose config";
  EXPECT_EQ(x["job"] ? x["job"].as<bool>() : false, native.job);
  EXPECT_EQ(x["optional"] ? x["optional"].as<bool>() : false, native.optional);
  EXPECT_EQ(x["ready"] && x["ready"]["topic_health"] ? x["ready"]["topic_health"].as<bool>() : false,
            native.ready.topic_health);

  // What a container run needs (docs/deploy.md): Fast DDS's loopback and shared-memory transports and unique
  // PIDs across the containers, the output folder at the same path inside and out, the image.
  EXPECT_EQ(docker["network_mode"].as<std::string>(""), "host");
  EXPECT_EQ(docker["ipc"].as<std::string>(""), "host");
  EXPECT_EQ(docker["pid"].as<std::string>(""), "host");
  EXPECT_EQ(docker["image"].as<std::string>(""), "rotamag-bench");
  EXPECT_EQ(docker["build"]["dockerfile"].as<std::string>(""), "deploy/Dockerfile");
  EXPECT_EQ(std::filesystem::path(docker["build"]["context"].as<std::string>("")).lexically_normal(),
            std::filesystem::path(ROTAMAG_BENCH_SOURCE_DIR).lexically_normal());
  ASSERT_TRUE(docker["volumes"].IsSequence());
  EXPECT_EQ(docker["volumes"][0].as<std::string>(""), out_dir + ":" + out_dir + ":rw");
}

void checkBothRunnersAgree(const std::string& path, const std::map<std::string, std::string>& vars) {
  const ComposeRun r = composeConfig(path, vars);
  ASSERT_EQ(r.code, 0) << path << " is not a valid Docker Compose file:\n" << r.err;
  // An undefined variable is only a warning to docker-compose (it becomes ""): none may be left.
  EXPECT_EQ(r.err.find("WARNING"), std::string::npos) << r.err;
  const YAML::Node docker = YAML::Load(r.out);
  const ComposeFile native = loadCompose(path, vars);
  ASSERT_EQ(docker["services"].size(), native.services.size());
  for (const auto& s : native.services) expectSameService(s, docker["services"][s.name], vars.at("ROTAMAG_OUT"));
}

}  // namespace

TEST(ComposeDocker, ShippedFilesAreValidAndBothRunnersReadTheSame) {
  if (!haveDockerCompose()) {
    GTEST_SKIP() << "docker-compose is not installed (Debian package docker-compose; deploy/setup.sh installs it): "
                    "the bench compose files were NOT validated as Docker Compose files";
  }
  // As rotamag-bench defines them (launcher_main.cpp), with values unlike the container defaults.
  std::map<std::string, std::string> vars = {
      {"ROTAMAG_BIN", "/lab/bin"},           {"ROTAMAG_SOURCE", "/lab/src"},
      {"ROTAMAG_CONFIG", "/lab/cfg"},        {"ROTAMAG_PLANT_CONFIG", "/lab/out/plant.yaml"},
      {"ROTAMAG_OUT", "/lab/out"},           {"ROTAMAG_DOMAIN_ID", "67"},
      {"ROTAMAG_SCENARIO_SCALE", "0.2"},     {"ROTAMAG_VISCOSITY_SCALE", "1.3"},
      {"ROTAMAG_CLOCK", "sim"},              {"ROTAMAG_LOCKSTEP_WAIT", "coil-drive,field-planner,scenario"},
  };
  checkBothRunnersAgree(file("bench.compose.yaml"), vars);
  vars["ROTAMAG_MAGNET_LOCALIZATION"] = "localization_magnet.yaml";
  vars["ROTAMAG_LOCKSTEP_WAIT"] = "motor-drive,field-planner,scenario";
  checkBothRunnersAgree(file("bench_magnet.compose.yaml"), vars);
  std::printf("[ compose  ] docker-compose config accepts both bench files and resolves them as rotamag-bench does; %s\n",
              engineNote().c_str());
}

TEST(ComposeDocker, ContainerDefaultsNeedNoVariables) {
  if (!haveDockerCompose()) GTEST_SKIP() << "docker-compose is not installed (Debian package docker-compose)";
  // Under Docker Compose nobody defines the launcher's variables: every one has the image's default
  // (deploy/Dockerfile: source in /opt/rotamag, executables in /opt/rotamag/build/bin).
  for (const char* name : {"bench.compose.yaml", "bench_magnet.compose.yaml"}) {
    const ComposeRun r = composeConfig(file(name), {});
    ASSERT_EQ(r.code, 0) << name << ":\n" << r.err;
    EXPECT_EQ(r.err.find("WARNING"), std::string::npos) << name << ": a variable without a default:\n" << r.err;
    const YAML::Node s = YAML::Load(r.out)["services"];
    EXPECT_EQ(s["plant"]["command"][0].as<std::string>(), "/opt/rotamag/build/bin/rotamag-plant-sim");
    EXPECT_EQ(s["scenario"]["environment"]["ROTAMAG_DOMAIN_ID"].as<std::string>(), "0");
    EXPECT_EQ(s["scenario"]["volumes"][0].as<std::string>(), "/tmp/rotamag-bench-out:/tmp/rotamag-bench-out:rw");
  }
}

TEST(ComposeDocker, DockerComposeRejectsTheNativeShorthand) {
  if (!haveDockerCompose()) GTEST_SKIP() << "docker-compose is not installed (Debian package docker-compose)";
  // Why the shipped files keep the bench settings in x-rotamag: the older top-level keys, which rotamag-bench
  // still reads, are not Docker Compose. This also shows the validation above can fail.
  const std::string dir = ::testing::TempDir() + "/compose_docker_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  auto write = [&](const std::string& n, const std::string& text) {
    std::ofstream(dir + "/" + n) << text;
    return dir + "/" + n;
  };
  const std::string shorthand = write("short.yaml", "services:\n  a:\n    image: x\n    command: [x]\n    job: true\n");
  ComposeRun r = composeConfig(shorthand, {});
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("'job'"), std::string::npos) << r.err;
  EXPECT_NO_THROW(parseCompose("services:\n  a:\n    command: [x]\n    job: true\n", {}));

  const std::string number = write("grace.yaml", "services:\n  a:\n    image: x\n    command: [x]\n    stop_grace_period: 15\n");
  r = composeConfig(number, {});
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("stop_grace_period"), std::string::npos) << r.err;
  EXPECT_THROW(loadCompose(number, {}), ComposeError);  // the native reader agrees

  const std::string ext = write("ext.yaml", "services:\n  a:\n    image: x\n    command: [x]\n    x-rotamag: {job: true}\n");
  r = composeConfig(ext, {});
  EXPECT_EQ(r.code, 0) << r.err;
  std::filesystem::remove_all(dir);
}
