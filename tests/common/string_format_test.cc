#include "common/string_format.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace slung {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(StringFormatTest, StrFormatIsSnprintfIntoAStringOfAnyLength) {
  EXPECT_EQ(StrFormat("%.4f kg, %d flights, %s", 0.5, 3, "ok"), "0.5000 kg, 3 flights, ok");
  EXPECT_EQ(StrFormat("%s", ""), "");
  const std::string long_text(1000, 'x');
  EXPECT_EQ(StrFormat("[%s]", long_text.c_str()), "[" + long_text + "]");
  EXPECT_EQ(StrFormat("%.0f", 1e300).size(), 301u);  // no truncation at a buffer size
}

TEST(StringFormatTest, FormatFiniteReplacesNonFiniteValues) {
  EXPECT_EQ(FormatFinite("%.2f", 1.005), StrFormat("%.2f", 1.005));
  EXPECT_EQ(FormatFinite("%.2f", std::nan("")), "n/a");
  EXPECT_EQ(FormatFinite("%.2f", -kInf), "n/a");
  EXPECT_EQ(FormatFinite("%.2f", kInf, "–"), "–");
}

TEST(StringFormatTest, FormatNumberSpellsNonFiniteValuesOneWay) {
  EXPECT_EQ(FormatNumber("%.10g", 0.1), "0.1");
  EXPECT_EQ(FormatNumber("%.10g", std::nan("")), "nan");
  EXPECT_EQ(FormatNumber("%.10g", -std::nan("")), "nan");  // printf: "-nan"
  EXPECT_EQ(FormatNumber("%8.3f", kInf), "inf");           // printf: "     inf"
  EXPECT_EQ(FormatNumber("%g", -kInf), "-inf");
}

}  // namespace
}  // namespace slung
