// The campaign journal: exact round trip, torn lines, campaign identity.
#include "campaigns/sweep_journal.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include "common/atomic_file.h"
#include "config/config_error.h"
#include "tests/common/scratch_directory.h"

namespace slung {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class SweepJournalTest : public slung::test::ScratchDirectoryTest {
 protected:
  void SetUp() override {
    ScratchDirectoryTest::SetUp();
    std::ofstream(dir_ / "scenario.yaml") << "simulation: {duration: 1}\n";
  }

  SweepConfig Config(int flights) {
    return ParseSweepConfig("scenario: scenario.yaml\nflights: " + std::to_string(flights) +
                                "\nmetrics: [position_iae, settling_time]\n",
                            "sweep.yaml", dir_.string());
  }
  static SweepFlight Flight(int index, double a, double b) {
    SweepFlight f;
    f.index = index;
    f.seed = SweepFlightSeed(0, index);  // the campaign's (seed 0)
    f.status = "ok";
    f.metrics = {a, b};
    return f;
  }
};

TEST_F(SweepJournalTest, LinesRoundTripEveryDoubleExactly) {
  std::mt19937_64 rng(1);
  std::uniform_int_distribution<std::uint64_t> bits;
  const double special[] = {0.0,
                            -0.0,
                            std::numeric_limits<double>::denorm_min(),
                            std::numeric_limits<double>::max(),
                            0.1,
                            1.0 / 3.0,
                            std::numeric_limits<double>::infinity(),
                            -std::numeric_limits<double>::infinity(),
                            std::numeric_limits<double>::quiet_NaN()};
  std::vector<double> values(std::begin(special), std::end(special));
  while (values.size() < 2000) {
    const std::uint64_t b = bits(rng);
    double v;
    std::memcpy(&v, &b, sizeof v);
    if (std::isfinite(v)) values.push_back(v);
  }
  for (size_t k = 0; k + 1 < values.size(); k += 2) {
    SweepFlight f = Flight(static_cast<int>(k), values[k], values[k + 1]);
    f.reason = "a \"quoted\", reason\twith\\escapes";
    const std::optional<SweepFlight> back = SweepFlightFromJsonLine(SweepFlightToJsonLine(f), 2);
    ASSERT_TRUE(back.has_value());
    EXPECT_TRUE(*back == f) << values[k] << " " << values[k + 1];
    if (std::isfinite(values[k])) {
      EXPECT_EQ(std::signbit(back->metrics[0]), std::signbit(values[k]));
    }
  }
  EXPECT_FALSE(SweepFlightFromJsonLine("{\"index\":1", 2));
  EXPECT_FALSE(SweepFlightFromJsonLine(SweepFlightToJsonLine(Flight(1, 1, 2)), 3));
}

TEST_F(SweepJournalTest, TornLastLinesAreIgnoredAndCutBeforeAppending) {
  const SweepConfig config = Config(10);
  const std::string out = (dir_ / "out").string();
  {
    SweepJournal journal(SweepJournalPath(out, 0));
    for (int i : {0, 1, 2}) journal.Append(Flight(i, i, 2.0 * i));
  }
  // An interrupted write: half a record without its newline.
  const std::string line = SweepFlightToJsonLine(Flight(3, 3, 6));
  {
    std::ofstream torn(SweepJournalPath(out, 0), std::ios::app);
    torn << line.substr(0, line.size() / 2);
  }
  std::vector<SweepFlight> read = ReadSweepJournal(out, config);
  ASSERT_EQ(read.size(), 3u);
  EXPECT_TRUE(read[2] == Flight(2, 2, 4));
  {
    SweepJournal journal(SweepJournalPath(out, 0));  // cuts the torn tail
    journal.Append(Flight(4, 4, 8));
  }
  // Another process's file is read too; an index outside the campaign is ignored.
  {
    SweepJournal other(SweepJournalPath(out, 1));
    other.Append(Flight(5, 5, 10));
    other.Append(Flight(1, 99, 99));  // a duplicate: the first record (rank-0 file) wins
    other.Append(Flight(12, 1, 1));
  }
  read = ReadSweepJournal(out, config);
  ASSERT_EQ(read.size(), 5u);
  const int expected[] = {0, 1, 2, 4, 5};
  for (int k = 0; k < 5; ++k) EXPECT_EQ(read[k].index, expected[k]);
  EXPECT_EQ(read[1].metrics[0], 1.0);
  EXPECT_EQ(ReadFile(SweepJournalPath(out, 0)).back(), '\n');
}

TEST_F(SweepJournalTest, ADirectoryOfAnotherCampaignIsRefusedUnlessRestarted) {
  const std::string out = (dir_ / "out").string();
  fs::create_directories(out);
  PrepareSweepDirectory(out, Config(10), false);
  PrepareSweepDirectory(out, Config(10), false);  // the same campaign resumes
  {
    SweepJournal journal(SweepJournalPath(out, 0));
    journal.Append(Flight(0, 1, 1));
  }
  try {
    PrepareSweepDirectory(out, Config(11), false);
    ADD_FAILURE() << "a changed sweep file was accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("campaign.json: this directory holds a campaign started "
                                    "from a different sweep or scenario file"));
    EXPECT_THAT(e.what(), HasSubstr("--restart"));
  }
  std::ofstream(fs::path(out) / "flights.csv") << "old\n";
  // Without campaign.json the journal cannot be matched to a campaign.
  fs::remove(fs::path(out) / "campaign.json");
  EXPECT_THAT([&] { PrepareSweepDirectory(out, Config(10), false); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("without its campaign.json")));
  PrepareSweepDirectory(out, Config(11), true);
  EXPECT_TRUE(ReadSweepJournal(out, Config(11)).empty());
  EXPECT_FALSE(fs::exists(fs::path(out) / "flights.csv"));  // no stale outputs beside it
  PrepareSweepDirectory(out, Config(11), false);
}

TEST_F(SweepJournalTest, FlightsOfAnotherSeedAreRefused) {
  const std::string out = (dir_ / "out").string();
  {
    SweepJournal journal(SweepJournalPath(out, 0));
    journal.Append(Flight(0, 1, 1));
    SweepFlight other = Flight(1, 2, 2);
    other.seed = SweepFlightSeed(7, 1);  // flown by a campaign with seed 7
    journal.Append(other);
  }
  EXPECT_THAT([&] { ReadSweepJournal(out, Config(10)); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr(
                  "flight 1 was flown with seed " + std::to_string(SweepFlightSeed(7, 1)))));
}

}  // namespace
}  // namespace slung
