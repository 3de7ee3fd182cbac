#include "analysis/csv_stream_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/time_series_csv.h"
#include "common/atomic_file.h"
#include "tests/common/scratch_directory.h"

namespace slung {
namespace {

namespace fs = std::filesystem;
using CsvStreamWriterTest = slung::test::ScratchDirectoryTest;

// Samples [begin, end) of a 3-column series with numbers of every length.
TimeSeries Rows(int begin, int end) {
  TimeSeries s(3, {"a", "b", "c"});
  for (int k = begin; k < end; ++k) {
    const double t = 0.01 * k;
    s.Append(t, Eigen::Vector3d(std::sin(t) * 1e-7, std::exp(t * 1e-3), k % 7 == 0 ? -0.0 : k));
  }
  return s;
}

TEST_F(CsvStreamWriterTest, PiecesGiveTheBytesOfTheWholeSeries) {
  // Pieces of uneven sizes (one empty), many buffer-fulls in all, and more pieces than may wait.
  const std::vector<int> ends = {1, 1, 300, 2000, 2001, 5000, 9000, 12000, 12001, 20000};
  const std::string path = (dir_ / "s.csv").string();
  std::vector<int> seen;
  {
    CsvStreamWriter writer(path, 3, {"a", "b", "c"}, 10, {},
                           [&seen](const TimeSeries& piece) { seen.push_back(piece.size()); });
    int begin = 0;
    for (int end : ends) {
      writer.Append(Rows(begin, end));
      begin = end;
    }
    EXPECT_FALSE(fs::exists(path)) << "nothing appears before Commit";
    writer.Commit();
  }
  EXPECT_EQ(ReadFile(path), FormatCsv(Rows(0, 20000)));
  // The observer saw every piece, in order.
  ASSERT_EQ(seen.size(), ends.size());
  int begin = 0;
  for (size_t i = 0; i < ends.size(); ++i) {
    EXPECT_EQ(seen[i], ends[i] - begin);
    begin = ends[i];
  }
}

TEST_F(CsvStreamWriterTest, NoPieceGivesTheHeaderAlone) {
  const std::string path = (dir_ / "empty.csv").string();
  CsvStreamWriter writer(path, 2, {"x", "y"});
  writer.Commit();
  EXPECT_EQ(ReadFile(path), FormatCsv(TimeSeries(2, {"x", "y"})));
}

TEST_F(CsvStreamWriterTest, AnUncommittedWriterLeavesNothing) {
  const std::string path = (dir_ / "s.csv").string();
  {
    CsvStreamWriter writer(path, 3, {"a", "b", "c"});
    writer.Append(Rows(0, 5000));
  }  // e.g. the flight failed: the thread stops and the temporary file goes
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(CsvStreamWriterTest, AnErrorOfTheWritingThreadReachesTheProducer) {
  const std::string path = (dir_ / "s.csv").string();
  CsvStreamWriter writer(path, 3, {"a", "b", "c"}, 10, {},
                         [](const TimeSeries&) { throw std::runtime_error("observer failed"); });
  // The error shows at the latest on Commit, and nothing is renamed into place.
  const auto feed_and_commit = [&] {
    for (int i = 0; i < 4 * CsvStreamWriter::kMaxPending; ++i) writer.Append(Rows(0, 10));
    writer.Commit();
  };
  EXPECT_THROW(feed_and_commit(), std::runtime_error);
  EXPECT_FALSE(fs::exists(path));
}

TEST_F(CsvStreamWriterTest, RejectsPiecesOfAnotherWidthAndBadDigits) {
  const std::string path = (dir_ / "s.csv").string();
  EXPECT_THROW(CsvStreamWriter(path, 3, {"a", "b", "c"}, 0), std::invalid_argument);
  EXPECT_THROW(CsvStreamWriter(path, 2, {"a", "b", "c"}), std::invalid_argument);
  CsvStreamWriter writer(path, 3, {"a", "b", "c"});
  EXPECT_THROW(writer.Append(TimeSeries(2, {"a", "b"})), std::invalid_argument);
  writer.Commit();
  EXPECT_THROW(writer.Append(Rows(0, 1)), std::logic_error);
}

}  // namespace
}  // namespace slung
