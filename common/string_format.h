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

}  // namespace slung
