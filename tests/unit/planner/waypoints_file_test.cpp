// The CLI's waypoint files (rotamag goal --path FILE): the good file reads back exactly; shapes, non-finite or
// negative values and unknown keys are errors that name the file and, for keys, the line.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "waypoints_file.h"

namespace rotamag {
namespace {

std::string writeFile(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / ("rotamag_waypoints_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

std::string errorOf(const std::string& path) {
  try {
    loadWaypoints(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(WaypointsFile, ReadsPositionsAndSpeeds) {
  const auto w = loadWaypoints(writeFile("ok.yaml",
                                         "waypoints:\n"
                                         "  - {position: [0.001, 0.002, -0.003], speed: 2.0e-4}\n"
                                         "  - {position: [0, 0, 0]}\n"));
  ASSERT_EQ(w.size(), 2u);
  EXPECT_DOUBLE_EQ(w[0].position.y(), 0.002);
  EXPECT_DOUBLE_EQ(w[0].speed, 2.0e-4);
  EXPECT_DOUBLE_EQ(w[1].speed, 0.0);
}

TEST(WaypointsFile, UnknownKeysNameTheFileAndLine) {
  const std::string root = errorOf(writeFile("root.yaml", "waypoints:\n  - {position: [0, 0, 0]}\nloop: true\n"));
  EXPECT_NE(root.find("root.yaml:3: unknown key 'loop'"), std::string::npos) << root;
  const std::string inner =
      errorOf(writeFile("inner.yaml", "waypoints:\n  - position: [0, 0, 0]\n    sped: 1.0e-4\n"));
  EXPECT_NE(inner.find("inner.yaml:3: waypoints[0]: unknown key 'sped'"), std::string::npos) << inner;
}

TEST(WaypointsFile, BadValuesAreRejected) {
  EXPECT_NE(errorOf(writeFile("neg.yaml", "waypoints:\n  - {position: [0, 0, 0], speed: -1}\n")), "");
  EXPECT_NE(errorOf(writeFile("nan.yaml", "waypoints:\n  - {position: [.nan, 0, 0]}\n")), "");
  EXPECT_NE(errorOf(writeFile("short.yaml", "waypoints:\n  - {position: [0, 0]}\n")), "");
  EXPECT_NE(errorOf(writeFile("empty.yaml", "waypoints: []\n")), "");
  EXPECT_NE(errorOf(writeFile("scalar.yaml", "7\n")), "");
}

}  // namespace
}  // namespace rotamag
