#include "common/string_format.h"

#include <cmath>
#include <cstdarg>
#include <cstdio>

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

}  // namespace slung
