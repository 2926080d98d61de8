// ROTAMAG_DDS_STATISTICS (docs/dds.md "Statistics"): an unknown statistics topic is named and nothing is created.
#include <cstdlib>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "rotamag/dds/node.h"

TEST(StatisticsEnvironment, UnknownTopicIsRejectedByName) {
  setenv("ROTAMAG_DDS_STATISTICS", "HISTORY_LATENCY_TOPIC;HISTROY_LATENCY", 1);
  try {
    rotamag::dds::Node node("statistics-typo");
    unsetenv("ROTAMAG_DDS_STATISTICS");
    FAIL() << "a misspelt statistics topic was accepted";
  } catch (const std::runtime_error& e) {
    unsetenv("ROTAMAG_DDS_STATISTICS");
    EXPECT_NE(std::string(e.what()).find("'HISTROY_LATENCY'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("ROTAMAG_DDS_STATISTICS"), std::string::npos) << e.what();
  }
}
