// Every trajectory.csv column is documented, in file order, and docs/outputs.md shows the table.
#include "closed_loop/flight_log_channel_docs.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "closed_loop/flight_log_channels.h"
#include "slung_source_paths.h"

namespace slung {
namespace {

TEST(FlightLogChannelDocsTest, OneRowPerLoggedChannelInOrder) {
  std::vector<std::string> documented;
  for (const FlightLogChannelDoc& d : FlightLogChannelDocs()) {
    documented.push_back(d.name);
    EXPECT_STRNE(d.meaning, "") << d.name;
    EXPECT_STRNE(d.frame, "") << d.name;
  }
  std::vector<std::string> logged = {"t"};
  // The last rows are the disturbance-adaptive controller's extra columns.
  for (const std::string& label : FlightLogChannels::ChannelLabels(true)) logged.push_back(label);
  EXPECT_EQ(documented, logged) << "add the new column's row to closed_loop/"
                                   "flight_log_channel_docs.cc and to docs/outputs.md";
  const auto& plain = FlightLogChannels::ChannelLabels();
  const auto& extended = FlightLogChannels::ChannelLabels(true);
  ASSERT_EQ(extended.size(), plain.size() + 3);
  EXPECT_TRUE(std::equal(plain.begin(), plain.end(), extended.begin()));
}

TEST(FlightLogChannelDocsTest, DocsShowTheGeneratedTable) {
  std::ifstream in(std::string(SLUNG_SOURCE_DIR) + "/docs/outputs.md");
  std::stringstream text;
  text << in.rdbuf();
  const std::string expected = FlightLogChannelsMarkdown();
  const std::string generated = std::string(SLUNG_BINARY_DIR) + "/outputs-columns.md";
  const bool found = text.str().find(expected) != std::string::npos;
  if (!found) std::ofstream(generated) << expected;
  EXPECT_TRUE(found) << "docs/outputs.md's trajectory.csv table differs from the generated one "
                     << "in " << generated;
}

}  // namespace
}  // namespace slung
