#include "closed_loop/flight_warnings.h"

#include <cmath>

#include "common/string_format.h"

namespace slung {

std::vector<std::string> FlightWarnings(const TimeSeries& log, const FlightWarningLimits& limits) {
  std::vector<std::string> warnings;
  const int n = log.size();
  if (n == 0) return warnings;
  const int c[3] = {log.ColumnIndex("x"), log.ColumnIndex("y"), log.ColumnIndex("z")};
  const int d[3] = {log.ColumnIndex("x_d"), log.ColumnIndex("y_d"), log.ColumnIndex("z_d")};
  const auto error = [&](int k) {
    double s = 0.0;
    for (int i = 0; i < 3; ++i) s += std::pow(log.value(k, c[i]) - log.value(k, d[i]), 2);
    return std::sqrt(s);
  };
  const double bound = error(0) + limits.max_error_growth;
  double peak = 0.0;
  double peak_time = log.time(0);
  for (int k = 0; k < n; ++k) {
    const double e = error(k);
    if (!(e <= peak)) {  // also takes a NaN, which then stays
      peak = e;
      peak_time = log.time(k);
      if (std::isnan(e)) break;
    }
  }
  if (!(peak <= bound)) {
    warnings.push_back(
        StrFormat("diverging: the position error reaches %.3g m at t = %.3g s, more than "
                  "|e_p(0)| + %g = %.3g m",
                  peak, peak_time, limits.max_error_growth, bound));
  }
  const double final_error = error(n - 1);
  if (!(final_error <= limits.max_final_error)) {
    warnings.push_back(
        StrFormat("far from the reference at the end: final position error %.3g m > %g m",
                  final_error, limits.max_final_error));
  }
  return warnings;
}

}  // namespace slung
