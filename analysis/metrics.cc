#include "analysis/metrics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "analysis/time_series_math.h"

namespace slung {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

bool HasColumn(const TimeSeries& s, const std::string& label) {
  return std::find(s.labels().begin(), s.labels().end(), label) != s.labels().end();
}

// ITAE needs time from the start of the run, not absolute time.
std::vector<double> ShiftedTimes(const std::vector<double>& t) {
  std::vector<double> shifted(t.size());
  for (size_t k = 0; k < t.size(); ++k) shifted[k] = t[k] - t.front();
  return shifted;
}

ChannelMetrics ChannelOf(const std::vector<double>& t, const std::vector<double>& t_shifted,
                         const Eigen::VectorXd& e, double window_begin, double window) {
  ChannelMetrics m;
  m.iae = IntegrateSamples(t, e, Integrand::kAbs);
  m.ise = IntegrateSamples(t, e, Integrand::kSquare);
  m.itae = IntegrateSamples(t_shifted, e, Integrand::kTimeAbs);
  m.peak = e.cwiseAbs().maxCoeff();
  m.steady_state_error =
      IntegrateSamplesBetween(t, e, Integrand::kValue, window_begin, t.back()) / window;
  m.final_error = e[e.size() - 1];
  return m;
}

double IaeOf(const TimeSeries& errors, int column) {
  return IntegrateChannel(errors, column, Integrand::kAbs);
}

void CheckSameHorizon(const TimeSeries& a, const TimeSeries& b) {
  if (a.size() < 2 || b.size() < 2) {
    throw std::invalid_argument("ComputeIaeRatios: each run needs at least two samples");
  }
  auto same = [](double p, double q) {
    return std::abs(p - q) <= 1e-9 * std::max(1.0, std::abs(p));
  };
  const double a0 = a.times().front(), a1 = a.times().back();
  const double b0 = b.times().front(), b1 = b.times().back();
  if (!same(a0, b0) || !same(a1, b1)) {
    throw std::invalid_argument("ComputeIaeRatios: runs cover different horizons [" +
                                std::to_string(a0) + ", " + std::to_string(a1) + "] and [" +
                                std::to_string(b0) + ", " + std::to_string(b1) + "]");
  }
}

}  // namespace

TimeSeries TrackingErrors(const TimeSeries& run) {
  const int ix = run.ColumnIndex("x"), iy = run.ColumnIndex("y"), iz = run.ColumnIndex("z");
  const int dx = run.ColumnIndex("x_d"), dy = run.ColumnIndex("y_d"), dz = run.ColumnIndex("z_d");
  const int ia = run.ColumnIndex("alpha"), ib = run.ColumnIndex("beta");
  TimeSeries errors(6, {"e_x", "e_y", "e_z", "alpha", "beta", "e_norm"});
  errors.Reserve(run.size());
  Eigen::VectorXd row(6);
  for (int k = 0; k < run.size(); ++k) {
    row[0] = run.value(k, ix) - run.value(k, dx);
    row[1] = run.value(k, iy) - run.value(k, dy);
    row[2] = run.value(k, iz) - run.value(k, dz);
    row[3] = run.value(k, ia);
    row[4] = run.value(k, ib);
    row[5] = row.head<3>().norm();
    errors.Append(run.time(k), row);
  }
  return errors;
}

double TotalVariation(const std::vector<double>& t, const Eigen::Ref<const Eigen::VectorXd>& x,
                      double t_begin, double t_end) {
  if (static_cast<Eigen::Index>(t.size()) != x.size()) {
    throw std::invalid_argument("TotalVariation: sizes differ");
  }
  double sum = 0.0;
  for (size_t k = 0; k + 1 < t.size(); ++k) {
    const double h = t[k + 1] - t[k];
    const double lo = std::max(t[k], t_begin);
    const double hi = std::min(t[k + 1], t_end);
    if (h > 0.0) {
      if (!(hi > lo)) continue;
      // A linear segment varies monotonically: its variation is |slope|·(clipped length).
      sum += std::abs(x[k + 1] - x[k]) * (hi - lo) / h;
    } else if (t[k] >= t_begin && t[k] <= t_end) {
      sum += std::abs(x[k + 1] - x[k]);  // a jump logged as two samples at one time
    }
  }
  return sum;
}

double SettlingTime(const std::vector<double>& t, const Eigen::Ref<const Eigen::VectorXd>& x,
                    double band) {
  if (t.empty() || static_cast<Eigen::Index>(t.size()) != x.size()) {
    throw std::invalid_argument("SettlingTime: need matching, non-empty samples");
  }
  int last_outside = -1;
  for (int k = static_cast<int>(t.size()) - 1; k >= 0; --k) {
    if (std::abs(x[k]) > band) {
      last_outside = k;
      break;
    }
  }
  if (last_outside < 0) return 0.0;
  if (last_outside == static_cast<int>(t.size()) - 1) return kInf;
  const int k = last_outside;
  const double a = std::abs(x[k]), b = std::abs(x[k + 1]);
  const double crossing = t[k] + (a - band) / (a - b) * (t[k + 1] - t[k]);
  return crossing - t.front();
}

RunMetrics ComputeRunMetrics(const TimeSeries& run, const MetricsOptions& options) {
  if (run.size() < 2) throw std::invalid_argument("ComputeRunMetrics: need at least two samples");
  if (!(options.steady_window > 0.0)) {
    throw std::invalid_argument("ComputeRunMetrics: steady_window must be positive");
  }
  if (!(options.settling_fraction > 0.0) && !(options.settling_band > 0.0)) {
    throw std::invalid_argument("ComputeRunMetrics: need a positive settling fraction or band");
  }
  const TimeSeries errors = TrackingErrors(run);
  const std::vector<double>& t = run.times();
  const std::vector<double> ts = ShiftedTimes(t);

  RunMetrics m;
  m.t_begin = t.front();
  m.t_end = t.back();
  m.steady_window = std::min(options.steady_window, m.t_end - m.t_begin);
  if (!(m.steady_window > 0.0)) throw std::invalid_argument("ComputeRunMetrics: zero-length run");
  const double window_begin = m.t_end - m.steady_window;

  ChannelMetrics* channels[] = {&m.x, &m.y, &m.z, &m.alpha, &m.beta};
  for (int c = 0; c < 5; ++c) {
    *channels[c] = ChannelOf(t, ts, errors.Column(c), window_begin, m.steady_window);
  }

  const Eigen::VectorXd norm = errors.Column(5);
  m.position_iae = IntegrateSamples(t, norm, Integrand::kAbs);
  m.steady_state_position_error =
      IntegrateSamplesBetween(t, norm, Integrand::kValue, window_begin, m.t_end) / m.steady_window;
  m.settling_band = options.settling_band > 0.0 ? options.settling_band
                                                : options.settling_fraction * norm.maxCoeff();
  if (m.settling_band > 0.0) {
    m.settling_time = SettlingTime(t, norm, m.settling_band);
  } else {
    m.settling_time = 0.0;  // the error is identically zero
  }
  m.settled = std::isfinite(m.settling_time);

  const Eigen::Vector3d e0(errors.value(0, 0), errors.value(0, 1), errors.value(0, 2));
  if (e0.norm() > 1e-12) {
    const Eigen::Vector3d direction = e0.normalized();
    double past = 0.0;
    for (int k = 0; k < errors.size(); ++k) {
      const Eigen::Vector3d e(errors.value(k, 0), errors.value(k, 1), errors.value(k, 2));
      past = std::max(past, -e.dot(direction));
    }
    m.overshoot = past;
    m.overshoot_percent = 100.0 * past / e0.norm();
  } else {
    m.overshoot = kNaN;
    m.overshoot_percent = kNaN;
  }

  m.peak_swing = 0.0;
  m.residual_swing = 0.0;
  for (int k = 0; k < errors.size(); ++k) {
    const double c = std::cos(errors.value(k, 3)) * std::cos(errors.value(k, 4));
    const double gamma = std::acos(std::clamp(c, -1.0, 1.0));
    m.peak_swing = std::max(m.peak_swing, gamma);
    if (t[k] >= window_begin) m.residual_swing = std::max(m.residual_swing, gamma);
  }

  if (HasColumn(run, "thrust")) {
    const Eigen::VectorXd f = run.Column("thrust");
    m.thrust_effort = IntegrateSamples(t, f, Integrand::kSquare);
    m.thrust_variation_rate = TotalVariation(t, f) / (m.t_end - m.t_begin);
    m.steady_thrust_variation_rate = TotalVariation(t, f, window_begin, m.t_end) / m.steady_window;
  } else {
    m.thrust_effort = m.thrust_variation_rate = m.steady_thrust_variation_rate = kNaN;
  }
  if (HasColumn(run, "tau_x") && HasColumn(run, "tau_y") && HasColumn(run, "tau_z")) {
    m.torque_effort = 0.0;
    for (const char* label : {"tau_x", "tau_y", "tau_z"}) {
      m.torque_effort += IntegrateSamples(t, run.Column(label), Integrand::kSquare);
    }
  } else {
    m.torque_effort = kNaN;
  }
  if (HasColumn(run, "m_hat")) {
    m.final_mass_estimate = run.value(run.size() - 1, run.ColumnIndex("m_hat"));
    m.mass_error = std::abs(m.final_mass_estimate - options.payload_mass);  // NaN if unknown
    m.relative_mass_error = options.payload_mass > 0.0 ? m.mass_error / options.payload_mass : kNaN;
  } else {
    m.final_mass_estimate = m.mass_error = m.relative_mass_error = kNaN;
  }
  return m;
}

IaeRatios ComputeIaeRatios(const TimeSeries& a, const TimeSeries& b, double common_step) {
  CheckSameHorizon(a, b);
  TimeSeries ea = TrackingErrors(a);
  TimeSeries eb = TrackingErrors(b);
  if (common_step > 0.0) {
    const std::vector<double> grid = UniformGrid(a.times().front(), a.times().back(), common_step);
    ea = Resample(ea, grid);
    eb = Resample(eb, grid);
  } else if (common_step < 0.0) {
    throw std::invalid_argument("ComputeIaeRatios: negative common_step");
  }
  IaeRatios r;
  double* out[] = {&r.x, &r.y, &r.z, &r.alpha, &r.beta};
  for (int c = 0; c < 5; ++c) *out[c] = IaeOf(ea, c) / IaeOf(eb, c);
  return r;
}

void to_json(nlohmann::json& j, const ChannelMetrics& m) {
  j = nlohmann::json{{"iae", m.iae},
                     {"ise", m.ise},
                     {"itae", m.itae},
                     {"peak", m.peak},
                     {"steady_state_error", m.steady_state_error},
                     {"final_error", m.final_error}};
}

void to_json(nlohmann::json& j, const RunMetrics& m) {
  // Non-finite values (a missing column, an unsettled run) are written as null by dump().
  j = nlohmann::json{
      {"horizon", {m.t_begin, m.t_end}},
      {"steady_window", m.steady_window},
      {"channels", {{"x", m.x}, {"y", m.y}, {"z", m.z}, {"alpha", m.alpha}, {"beta", m.beta}}},
      {"position",
       {{"iae", m.position_iae},
        {"steady_state_error", m.steady_state_position_error},
        {"settling_band", m.settling_band},
        {"settling_time", m.settling_time},
        {"settled", m.settled},
        {"overshoot", m.overshoot},
        {"overshoot_percent", m.overshoot_percent}}},
      {"swing", {{"peak", m.peak_swing}, {"residual", m.residual_swing}}},
      {"effort", {{"thrust_squared", m.thrust_effort}, {"torque_squared", m.torque_effort}}},
      {"mass",
       {{"final_estimate", m.final_mass_estimate},
        {"error", m.mass_error},
        {"relative_error", m.relative_mass_error}}},
      {"chattering",
       {{"thrust_variation_rate", m.thrust_variation_rate},
        {"steady_thrust_variation_rate", m.steady_thrust_variation_rate}}}};
}

void to_json(nlohmann::json& j, const IaeRatios& r) {
  j = nlohmann::json{{"x", r.x}, {"y", r.y}, {"z", r.z}, {"alpha", r.alpha}, {"beta", r.beta}};
}

}  // namespace slung
