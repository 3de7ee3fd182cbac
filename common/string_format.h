#pragma once

#include <string>

namespace slung {

/// std::snprintf into a std::string, of any length. Numbers are formatted in the C locale
/// unless the program called setlocale(LC_NUMERIC, ...) (slung does not).
std::string StrFormat(const char* format, ...) __attribute__((format(printf, 1, 2)));

/// StrFormat(format, x) for a finite x, else `non_finite` (a report table's cell).
std::string FormatFinite(const char* format, double x, const char* non_finite = "n/a");

/// StrFormat(format, x) for a finite x, else "nan", "inf" or "-inf" whatever the format and the
/// NaN's sign bit (printf writes "-nan" for some NaNs), as CSV and YAML readers expect.
std::string FormatNumber(const char* format, double x);

/// Longest text AppendSignificant writes for one number ("-1.2345678901234567e-308").
inline constexpr int kMaxSignificantChars = 32;

/// Writes x as printf "%.<digits>g" does in the C locale (std::to_chars with a precision is
/// specified to give exactly those bytes, without printf's locale and format parsing), or
/// "nan", "inf", "-inf", at `out`, which has room for kMaxSignificantChars. Returns the end;
/// the bytes between it and out + kMaxSignificantChars may be overwritten (scratch).
/// `digits` is in [1, 17].
char* WriteSignificant(double x, int digits, char* out);

/// WriteSignificant appended to `out`: FormatNumber("%.<digits>g", x), byte for byte.
void AppendSignificant(double x, int digits, std::string* out);

}  // namespace slung
