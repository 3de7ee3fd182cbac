#include "common/string_format.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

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

// Independent reference: the C library's printf.
std::string Printf(double x, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*g", digits, x);
  return std::string(buffer);
}

// Values that stress "%g": every exponent (random bit patterns), subnormals, the switch
// between fixed and exponent notation after rounding (9.9999999995e-5, 999999.99995, ...),
// decimal ties that are not ties in binary, integers and signed zeros.
std::vector<double> HardValues() {
  std::vector<double> values = {0.0,
                                -0.0,
                                1.0,
                                -1.0,
                                0.1,
                                0.5,
                                1e-5,
                                1e-4,
                                9.9999999995e-5,
                                99999.999995,
                                999999.99995,
                                9999999999.5,
                                1e16,
                                1e17,
                                1e21,
                                123456789012345678.0,
                                5e-324,
                                -5e-324,
                                2.2250738585072014e-308,
                                1.7976931348623157e308,
                                0.30000000000000004,
                                2.5,
                                0.125,
                                1e-300};
  std::mt19937_64 rng(20260418);
  std::uniform_real_distribution<double> mantissa(-10.0, 10.0);
  std::uniform_int_distribution<int> exponent(-12, 12);
  for (int i = 0; i < 200000; ++i) {
    uint64_t bits = rng();
    double x;
    std::memcpy(&x, &bits, sizeof(x));
    if (std::isfinite(x)) values.push_back(x);
    values.push_back(mantissa(rng) * std::pow(10.0, exponent(rng)));
    // A decimal number with 11 digits ending in 5: the 10-digit rounding tie in decimal.
    values.push_back((static_cast<double>(rng() % 100000000000ull) * 10 + 5) *
                     std::pow(10.0, exponent(rng) - 11));
  }
  // Exact binary ties of the 10-digit rounding (round half to even), both parities.
  for (double tie : {1234567890.5, 1234567891.5, 999999999.5, 0.5, 2.5e-10 + 0.0}) {
    values.insert(values.end(), {tie, -tie});
  }
  // Where the formatter's exact power-of-ten scaling stops (10^-13 and 10^31 at 10 digits).
  for (int k = -40; k <= 40; ++k) {
    const double p = std::pow(10.0, k);
    values.insert(values.end(), {9.99999999949 * p, 9.9999999995 * p, 1.00000000049 * p});
  }
  for (int k = -20; k <= 20; ++k) {
    const double p = std::pow(10.0, k);
    values.insert(values.end(), {p, std::nextafter(p, 0.0), std::nextafter(p, 1e300), -p});
  }
  return values;
}

TEST(StringFormatTest, AppendSignificantWritesPrintfsBytesForEveryPrecision) {
  const std::vector<double> values = HardValues();
  int mismatches = 0;
  for (int digits = 1; digits <= 17; ++digits) {
    // All precisions on a sample, the CSV's 10 digits on everything.
    const size_t step = digits == 10 ? 1 : 13;
    for (size_t i = 0; i < values.size(); i += step) {
      std::string ours = "x";
      AppendSignificant(values[i], digits, &ours);
      std::string expected = "x";
      expected.append(Printf(values[i], digits));
      if (ours != expected && ++mismatches <= 5) {
        ADD_FAILURE() << "%." << digits << "g of " << Printf(values[i], 17) << ": " << ours
                      << " != " << expected;
      }
    }
  }
  EXPECT_EQ(mismatches, 0);
}

// WriteSignificant may use its room as scratch, but never the bytes past it: a row of the CSV
// writes the next number right behind.
TEST(StringFormatTest, WriteSignificantStaysWithinItsRoom) {
  const std::vector<double> values = HardValues();
  int overruns = 0, mismatches = 0;
  for (int digits = 1; digits <= 17; ++digits) {
    for (size_t i = 0; i < values.size(); i += 7) {
      char buffer[kMaxSignificantChars + 16];
      std::memset(buffer, '#', sizeof(buffer));
      char* end = WriteSignificant(values[i], digits, buffer);
      const bool overran = std::string(buffer + kMaxSignificantChars, 16) != std::string(16, '#');
      if (overran && ++overruns <= 5) {
        ADD_FAILURE() << "%." << digits << "g of " << Printf(values[i], 17) << " wrote past "
                      << kMaxSignificantChars << " bytes";
      }
      if (std::string(buffer, end) != Printf(values[i], digits)) ++mismatches;
    }
  }
  EXPECT_EQ(overruns, 0);
  EXPECT_EQ(mismatches, 0);
}

TEST(StringFormatTest, AppendSignificantSpellsNonFiniteValuesAsFormatNumber) {
  for (double x : {std::nan(""), -std::nan(""), kInf, -kInf}) {
    std::string ours;
    AppendSignificant(x, 10, &ours);
    EXPECT_EQ(ours, FormatNumber("%.10g", x));
  }
  char buffer[kMaxSignificantChars];
  const double widest = -2.2250738585072014e-308;
  EXPECT_LE(WriteSignificant(widest, 17, buffer) - buffer, kMaxSignificantChars);
}

}  // namespace
}  // namespace slung
