#include "common/string_format.h"

#include <charconv>
#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstring>

namespace slung {
namespace {

// Powers of ten that doubles hold exactly.
constexpr double kExactPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                  1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                  1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
constexpr int kMaxExactPow10 = 22;
// The fast path's widest precision: 10^digits stays far inside a double's 2^53.
constexpr int kMaxFastDigits = 12;

constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// The six decimal digits of x < 10^6 at `out`, leading zeros kept.
void WriteSixDigits(uint32_t x, char* out) {
  const uint32_t rest = x % 10000;
  std::memcpy(out, kDigitPairs + 2 * (x / 10000), 2);
  std::memcpy(out + 2, kDigitPairs + 2 * (rest / 100), 2);
  std::memcpy(out + 4, kDigitPairs + 2 * (rest % 100), 2);
}

// The kMaxFastDigits decimal digits of n < 10^kMaxFastDigits at `out`, leading zeros kept: two
// independent halves, so the divisions form two short chains instead of one long one.
void WriteTwelveDigits(uint64_t n, char* out) {
  WriteSixDigits(static_cast<uint32_t>(n / 1000000), out);
  WriteSixDigits(static_cast<uint32_t>(n % 1000000), out + 6);
}

// 16 bytes from `from` to `to`: a fixed size, so the compiler moves them inline.
void CopySixteen(const char* from, char* to) { std::memcpy(to, from, 16); }

// |x| * 10^k for |k| <= kMaxExactPow10, rounded once (the power itself is exact).
double ScaleByPow10(double x, int k) { return k >= 0 ? x * kExactPow10[k] : x / kExactPow10[-k]; }

// "%.<digits>g" of a finite x by integer arithmetic: |x| scaled by an exact power of ten into
// [10^(digits-1), 10^digits) with one rounding (relative error at most 2^-53), then rounded to
// an integer. That rounding is the exact one unless the scaled value lies within the error
// bound of a half-integer; then, and outside the exponents the power table covers, nullptr
// tells the caller to use std::to_chars, which is exact everywhere but several times slower.
char* WriteSignificantFast(double x, int digits, char* out) {
  if (digits > kMaxFastDigits) return nullptr;
  if (x == 0.0) {
    if (std::signbit(x)) *out++ = '-';
    *out++ = '0';
    return out;
  }
  const double a = std::fabs(x);
  uint64_t bits = 0;
  std::memcpy(&bits, &a, sizeof(bits));
  const int biased = static_cast<int>(bits >> 52);  // a in [2^(biased-1023), 2^(biased-1022))
  if (biased == 0) return nullptr;                  // subnormal
  // floor(log10 a) is this or one more (78913 / 2^18 is log10 2, exact for |b| < 1100).
  int exponent = ((biased - 1023) * 78913) >> 18;
  const double low = kExactPow10[digits - 1], high = kExactPow10[digits];
  int k = digits - 1 - exponent;
  if (k < -kMaxExactPow10 || k > kMaxExactPow10) return nullptr;
  double y = ScaleByPow10(a, k);
  if (y >= high) {
    ++exponent;
    if (--k < -kMaxExactPow10) return nullptr;
    y = ScaleByPow10(a, k);
  }
  if (y < low || y >= high) return nullptr;
  const uint64_t whole = static_cast<uint64_t>(y);         // floor: y > 0
  const double fraction = y - static_cast<double>(whole);  // exact: y < 2^53
  // Eight times the rounding error of y: ties and near-ties go to std::to_chars.
  const double margin = high * 0x1p-50;
  if (std::fabs(fraction - 0.5) <= margin) return nullptr;
  uint64_t n = whole + (fraction > 0.5 ? 1 : 0);
  if (n == static_cast<uint64_t>(high)) {  // rounded up to the next power of ten
    n = static_cast<uint64_t>(low);
    ++exponent;
  }
  // The digits, then NUL bytes: the copies below move a fixed 16 bytes (two register moves, no
  // call to memcpy) and advance by the real length; `out` has room for kMaxSignificantChars.
  char buffer[32] = {};
  WriteTwelveDigits(n, buffer);
  const char* mantissa = buffer + kMaxFastDigits - digits;  // n < 10^digits: the rest are zeros
  int length = digits;                                      // %g drops trailing zeros
  while (length > 1 && mantissa[length - 1] == '0') --length;
  if (std::signbit(x)) *out++ = '-';
  if (exponent >= -4 && exponent < digits) {  // fixed notation
    if (exponent >= 0) {
      CopySixteen(mantissa, out);
      out += exponent + 1;
      if (length > exponent + 1) {
        *out++ = '.';
        CopySixteen(mantissa + exponent + 1, out);
        out += length - exponent - 1;
      }
    } else {
      CopySixteen("0.00000000000000", out);
      out += 1 - exponent;
      CopySixteen(mantissa, out);
      out += length;
    }
    return out;
  }
  *out++ = mantissa[0];
  if (length > 1) {
    *out++ = '.';
    CopySixteen(mantissa + 1, out);
    out += length - 1;
  }
  *out++ = 'e';
  *out++ = exponent < 0 ? '-' : '+';
  const int e = exponent < 0 ? -exponent : exponent;
  if (e >= 100) *out++ = static_cast<char>('0' + e / 100);
  std::memcpy(out, kDigitPairs + 2 * (e % 100), 2);
  return out + 2;
}

}  // namespace

std::string StrFormat(const char* format, ...) {
  char buffer[256];
  va_list args;
  va_start(args, format);
  va_list again;
  va_copy(again, args);
  const int n = std::vsnprintf(buffer, sizeof(buffer), format, args);
  va_end(args);
  std::string out;
  if (n < 0) {
    va_end(again);
    return out;
  }
  if (static_cast<size_t>(n) < sizeof(buffer)) {
    out.assign(buffer, static_cast<size_t>(n));
  } else {
    out.resize(static_cast<size_t>(n) + 1);
    std::vsnprintf(out.data(), out.size(), format, again);
    out.resize(static_cast<size_t>(n));
  }
  va_end(again);
  return out;
}

std::string FormatFinite(const char* format, double x, const char* non_finite) {
  if (!std::isfinite(x)) return non_finite;
  return StrFormat(format, x);
}

std::string FormatNumber(const char* format, double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return StrFormat(format, x);
}

char* WriteSignificant(double x, int digits, char* out) {
  if (std::isnan(x)) return static_cast<char*>(std::memcpy(out, "nan", 3)) + 3;
  if (std::isinf(x)) {
    return x > 0 ? static_cast<char*>(std::memcpy(out, "inf", 3)) + 3
                 : static_cast<char*>(std::memcpy(out, "-inf", 4)) + 4;
  }
  if (char* end = WriteSignificantFast(x, digits, out)) return end;
  // "%.17g" of any double fits: sign, 17 digits, point, "e-308".
  return std::to_chars(out, out + kMaxSignificantChars, x, std::chars_format::general, digits).ptr;
}

void AppendSignificant(double x, int digits, std::string* out) {
  char buffer[kMaxSignificantChars];
  out->append(buffer, WriteSignificant(x, digits, buffer));
}

}  // namespace slung
