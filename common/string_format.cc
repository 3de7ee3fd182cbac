#include "common/string_format.h"

#include <charconv>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>

namespace slung {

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
  // "%.17g" of any double fits: sign, 17 digits, point, "e-308".
  return std::to_chars(out, out + kMaxSignificantChars, x, std::chars_format::general, digits).ptr;
}

void AppendSignificant(double x, int digits, std::string* out) {
  char buffer[kMaxSignificantChars];
  out->append(buffer, WriteSignificant(x, digits, buffer));
}

}  // namespace slung
