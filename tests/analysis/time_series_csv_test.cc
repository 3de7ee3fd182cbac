#include "analysis/time_series_csv.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include "tests/common/scratch_directory.h"

namespace slung {
namespace {

namespace fs = std::filesystem;
using TimeSeriesCsvTest = slung::test::ScratchDirectoryTest;

TimeSeries Example() {
  TimeSeries s(2, {"x", "y"});
  s.Append(0.0, Eigen::Vector2d(1.0 / 3.0, -2.5e-12));
  s.Append(0.1, Eigen::Vector2d(12345.678901234, std::numeric_limits<double>::quiet_NaN()));
  s.Append(0.2, Eigen::Vector2d(-std::numeric_limits<double>::infinity(), 0.0));
  return s;
}

TEST_F(TimeSeriesCsvTest, CsvFormatIsFixedAndRoundTrips) {
  const TimeSeries s = Example();
  const std::string text = FormatCsv(s);
  EXPECT_EQ(text,
            "t,x,y\n"
            "0,0.3333333333,-2.5e-12\n"
            "0.1,12345.6789,nan\n"
            "0.2,-inf,0\n");
  EXPECT_EQ(FormatCsv(s), text);  // same inputs, same bytes

  const std::string path = (dir_ / "s.csv").string();
  WriteCsv(path, s, 17);
  const TimeSeries r = ReadCsv(path);
  ASSERT_EQ(r.size(), s.size());
  EXPECT_EQ(r.labels(), s.labels());
  for (int k = 0; k < s.size(); ++k) {
    EXPECT_EQ(r.time(k), s.time(k));  // 17 digits round-trip doubles exactly
    for (int c = 0; c < 2; ++c) {
      if (std::isnan(s.value(k, c))) {
        EXPECT_TRUE(std::isnan(r.value(k, c)));
      } else {
        EXPECT_EQ(r.value(k, c), s.value(k, c));
      }
    }
  }
}

TEST_F(TimeSeriesCsvTest, StreamedFileHasTheBytesOfTheWholeText) {
  // Many buffer-fulls of rows, with numbers of every length, and the header.
  TimeSeries s(3, {"a", "b", "c"});
  for (int k = 0; k < 20000; ++k) {
    const double t = 0.01 * k;
    s.Append(t, Eigen::Vector3d(std::sin(t) * 1e-7, std::exp(t * 1e-3), k % 7 == 0 ? -0.0 : k));
  }
  const std::string path = (dir_ / "long.csv").string();
  WriteCsv(path, s);
  EXPECT_EQ(ReadFile(path), FormatCsv(s));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
  TimeSeries empty(1, {"x"});
  WriteCsv(path, empty);
  EXPECT_EQ(ReadFile(path), "t,x\n");
}

TEST_F(TimeSeriesCsvTest, UnlabelledColumnsGetNames) {
  TimeSeries s(2);
  s.Append(1.0, Eigen::Vector2d(2.0, 3.0));
  EXPECT_EQ(FormatCsv(s), "t,c0,c1\n1,2,3\n");
}

TEST_F(TimeSeriesCsvTest, MalformedCsvNamesSourceAndLine) {
  EXPECT_THAT([] { ParseCsv("t,x\n0,1\n0.1,abc\n", "run.csv"); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("run.csv:3")));
  EXPECT_THROW(ParseCsv("t,x\n0,1,2\n"), std::invalid_argument);
  EXPECT_THROW(ParseCsv("t,x\n1,1\n0,1\n"), std::invalid_argument);  // time goes backwards
  EXPECT_THROW(ParseCsv(""), std::invalid_argument);
  EXPECT_THROW(ReadCsv((dir_ / "absent.csv").string()), FileError);
}

}  // namespace
}  // namespace slung
