#include "stability/disk_margin.h"

#include <cmath>
#include <complex>
#include <limits>
#include <sstream>

#include "common/string_format.h"
#include "stability/closed_loop_matrix.h"

namespace slung {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// |S − T|/2 = |1 − L| / (2 |1 + L|) at s = jω.
double Peak(const Eigen::MatrixXd& a, const Eigen::VectorXd& b, const Eigen::RowVectorXd& k,
            double w) {
  const int n = static_cast<int>(a.rows());
  const Eigen::MatrixXcd m = std::complex<double>(0.0, w) * Eigen::MatrixXcd::Identity(n, n) -
                             a.cast<std::complex<double>>();
  const Eigen::VectorXcd x = m.partialPivLu().solve(b.cast<std::complex<double>>());
  const std::complex<double> l = (k.cast<std::complex<double>>() * x)(0);
  return std::abs(1.0 - l) / (2.0 * std::abs(1.0 + l));
}

nlohmann::json MarginJson(const DiskMargin& d) {
  auto number = [](double x) {
    return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
  };
  return {{"alpha", number(d.alpha)},
          {"frequency", number(d.frequency)},
          {"gain_lower", number(d.gain_lower)},
          {"gain_upper", number(d.gain_upper)},
          {"phase_degrees", number(d.phase_degrees)}};
}

DiskMargin Swing(const SwingBlockGains& g, double sign, double l, double gravity) {
  Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
  a(0, 1) = 1.0;
  a(2, 3) = 1.0;
  a(3, 2) = -gravity / l;
  const Eigen::Vector4d b(0.0, 1.0, 0.0, sign / l);
  Eigen::RowVector4d k(g.kp_position, g.kd_position, sign * l * g.kp_swing, sign * l * g.kd_swing);
  return ComputeDiskMargin(a, b, k);
}

}  // namespace

DiskMargin ComputeDiskMargin(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                             const Eigen::RowVectorXd& k) {
  DiskMargin d;
  if (SpectralAbscissa(a - b * k) >= 0.0) return d;
  constexpr int kPoints = 4000;
  double best = 0.0, best_w = 0.0;
  int best_i = 0;
  auto w_at = [](double i) { return std::pow(10.0, -3.0 + 6.0 * i / kPoints); };
  for (int i = 0; i <= kPoints; ++i) {
    const double p = Peak(a, b, k, w_at(i));
    if (p > best) best = p, best_w = w_at(i), best_i = i;
  }
  // Golden section on log ω around the grid maximum.
  double lo = std::max(0.0, best_i - 1.0), hi = std::min<double>(kPoints, best_i + 1.0);
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 60; ++it) {
    const double x1 = hi - r * (hi - lo), x2 = lo + r * (hi - lo);
    if (Peak(a, b, k, w_at(x1)) > Peak(a, b, k, w_at(x2))) {
      hi = x2;
    } else {
      lo = x1;
    }
  }
  const double refined = Peak(a, b, k, w_at(0.5 * (lo + hi)));
  if (refined > best) best = refined, best_w = w_at(0.5 * (lo + hi));
  d.alpha = 1.0 / best;
  d.frequency = best_w;
  const double h = 0.5 * d.alpha;
  d.gain_lower = std::max(0.0, (1.0 - h) / (1.0 + h));
  d.gain_upper = h >= 1.0 ? kInf : (1.0 + h) / (1.0 - h);
  d.phase_degrees = 2.0 * std::atan(h) * 180.0 / M_PI;
  return d;
}

std::vector<DiskMarginRow> DiskMargins(const GainSchedule& schedule,
                                       const std::vector<double>& masses, double cable_length,
                                       double gravity) {
  std::vector<DiskMarginRow> rows;
  for (double m : masses) {
    const PositionGains g = schedule.Evaluate(m);
    DiskMarginRow r;
    r.payload_mass = m;
    Eigen::Matrix2d a;
    a << 0.0, 1.0, 0.0, 0.0;
    r.thrust =
        ComputeDiskMargin(a, Eigen::Vector2d(0.0, 1.0), Eigen::RowVector2d(g.kpq(2), g.kdq(2)));
    r.x_acceleration = Swing(XBetaGains(g), -1.0, cable_length, gravity);
    r.y_acceleration = Swing(YAlphaGains(g), +1.0, cable_length, gravity);
    rows.push_back(r);
  }
  return rows;
}

std::string FormatDiskMarginText(const std::vector<DiskMarginRow>& rows) {
  std::ostringstream out;
  out << "\nDisk margins (loop broken at the collective thrust and at the horizontal acceleration\n"
      << "  command; gain range and phase tolerated together, symmetric disk)\n";
  out << StrFormat("%10s %8s %20s %9s %8s %20s %9s\n", "m_p [kg]", "thrust", "gain", "phase",
                   "x accel", "gain", "phase");
  auto gain = [](const DiskMargin& d) {
    return std::isfinite(d.gain_upper) ? StrFormat("[%.3g, %.3g]", d.gain_lower, d.gain_upper)
                                       : StrFormat("[%.3g, inf)", d.gain_lower);
  };
  for (const DiskMarginRow& r : rows) {
    out << StrFormat("%10.4g %8.4g %20s %8.3g° %8.4g %20s %8.3g°\n", r.payload_mass, r.thrust.alpha,
                     gain(r.thrust).c_str(), r.thrust.phase_degrees, r.x_acceleration.alpha,
                     gain(r.x_acceleration).c_str(), r.x_acceleration.phase_degrees);
  }
  return out.str();
}

nlohmann::json DiskMarginsToJson(const std::vector<DiskMarginRow>& rows) {
  nlohmann::json j = nlohmann::json::array();
  for (const DiskMarginRow& r : rows) {
    j.push_back({{"payload_mass", r.payload_mass},
                 {"thrust", MarginJson(r.thrust)},
                 {"x_acceleration", MarginJson(r.x_acceleration)},
                 {"y_acceleration", MarginJson(r.y_acceleration)}});
  }
  return j;
}

}  // namespace slung
