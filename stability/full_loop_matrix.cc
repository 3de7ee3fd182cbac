#include "stability/full_loop_matrix.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "common/string_format.h"
#include "stability/closed_loop_matrix.h"
#include "systems/controllers/geometric_attitude_controller.h"

namespace slung {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kAttitude = 10;
constexpr int kRates = 13;

nlohmann::json Number(double x) {
  if (!std::isfinite(x)) return nullptr;
  return x;
}

bool Stable(const PositionGains& k, const FullLoopParameters& p, double margin) {
  return SpectralAbscissa(FullHoverLoopMatrix(k, p)) <= -margin;
}

// Bisects a pass/fail boundary between `good` and `bad` to 0.1 % (relative).
double Bisect(double good, double bad, const std::function<bool(double)>& pass) {
  while (std::abs(bad - good) > 1e-3 * std::abs(good)) {
    const double mid = std::sqrt(good * bad);
    (pass(mid) ? good : bad) = mid;
  }
  return good;
}

ToleratedRange Range(double nominal, const std::function<bool(double)>& pass) {
  ToleratedRange r;
  if (!pass(nominal)) return {kNaN, kNaN, false, false};
  constexpr int kSteps = 100;  // per decade side
  const double ratio = std::pow(10.0, 1.0 / kSteps);
  r.hi = nominal * 10.0;
  r.hi_open = true;
  for (double x = nominal * ratio, last = nominal; x <= nominal * 10.0 * (1 + 1e-12);
       last = x, x *= ratio) {
    if (!pass(x)) {
      r.hi = Bisect(last, x, pass);
      r.hi_open = false;
      break;
    }
  }
  r.lo = nominal / 10.0;
  r.lo_open = true;
  for (double x = nominal / ratio, last = nominal; x >= nominal / 10.0 * (1 - 1e-12);
       last = x, x /= ratio) {
    if (!pass(x)) {
      r.lo = Bisect(last, x, pass);
      r.lo_open = false;
      break;
    }
  }
  return r;
}

nlohmann::json RangeJson(const ToleratedRange& r) {
  return {
      {"lo", Number(r.lo)}, {"hi", Number(r.hi)}, {"lo_open", r.lo_open}, {"hi_open", r.hi_open}};
}

std::string RangeText(const ToleratedRange& r) {
  if (!std::isfinite(r.lo)) return "-";
  return StrFormat("%s%.4g, %.4g%s", r.lo_open ? "(<=" : "[", r.lo, r.hi, r.hi_open ? "+)" : "]");
}

}  // namespace

Eigen::MatrixXd FullHoverLoopMatrix(const PositionGains& k, const FullLoopParameters& p) {
  const double mq = p.quadrotor_mass, mqh = p.assumed_quadrotor_mass, mp = p.payload_mass;
  const double l = p.cable_length, g = p.gravity;
  if (!(mq > 0.0) || !(mqh > 0.0) || !(mp >= 0.0) || !(l > 0.0) ||
      !(p.assumed_cable_length > 0.0) || !(p.attitude_frequency > 0.0)) {
    throw std::invalid_argument("FullHoverLoopMatrix: masses, lengths and frequency must be > 0");
  }
  using Q = ClosedLoopState;
  const double f = (mq + mp) * g;
  // The controller's A2 rows (its L̂): a_h = u_q + L̂ E u_L on (e_p, ė_p, γ, γ̇).
  const Matrix10d a2_hat = ClosedLoopMatrix(k, p.assumed_cable_length, g);
  const AttitudeGains att =
      AttitudeGains::FromBandwidth(p.inertia_diagonal, p.attitude_frequency, p.attitude_damping);
  Eigen::MatrixXd fdh = Eigen::MatrixXd::Zero(2, kFullLoopSize);
  fdh.leftCols(Q::kSize) = mqh * a2_hat.block(Q::kVelocityError, 0, 2, Q::kSize);
  // The controller's n nᵀ(g e_3 + a) term: at the offset hover a_z = u_z* with
  // g + u_z* = g (m_q + m_p)/(m̂_q + m_p), which cancels the true cable pull m_p g n_h only
  // when m̂_q = m_q.
  const double g_hover = g * (mq + mp) / (mqh + mp);
  fdh(0, Q::kSwingAngle + 1) -= mp * g_hover;  // −m_p (g + u_z*) n_x, n_x = β
  fdh(1, Q::kSwingAngle + 0) += mp * g_hover;  // n_y = −α
  // p̈_h = (F_h + m_p g n_h)/m_q.
  Eigen::MatrixXd acc = Eigen::MatrixXd::Zero(2, kFullLoopSize);
  acc(0, Q::kSwingAngle + 1) += mp * g / mq;
  acc(1, Q::kSwingAngle + 0) -= mp * g / mq;
  acc(0, kAttitude + 1) += f / mq;
  acc(1, kAttitude + 0) -= f / mq;

  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(kFullLoopSize, kFullLoopSize);
  for (int i = 0; i < 3; ++i) a(Q::kPositionError + i, Q::kVelocityError + i) = 1.0;
  a.row(Q::kVelocityError + 0) = acc.row(0);
  a.row(Q::kVelocityError + 1) = acc.row(1);
  const double vertical_scale = (mqh + mp) / (mq + mp);
  a(Q::kVelocityError + 2, Q::kPositionError + 2) = -vertical_scale * k.kpq(2);
  a(Q::kVelocityError + 2, Q::kVelocityError + 2) = -vertical_scale * k.kdq(2);
  a(Q::kSwingAngle + 0, Q::kSwingRate + 0) = 1.0;
  a(Q::kSwingAngle + 1, Q::kSwingRate + 1) = 1.0;
  // γ̈ = (1/L) Eᵀ p̈ − (g/L) γ with e2 = e_y, e3 = −e_x.
  a.row(Q::kSwingRate + 0) = acc.row(1) / l;
  a.row(Q::kSwingRate + 1) = -acc.row(0) / l;
  a(Q::kSwingRate + 0, Q::kSwingAngle + 0) -= g / l;
  a(Q::kSwingRate + 1, Q::kSwingAngle + 1) -= g / l;
  Eigen::MatrixXd theta_d = Eigen::MatrixXd::Zero(3, kFullLoopSize);
  theta_d.row(0) = -fdh.row(1) / f;
  theta_d.row(1) = fdh.row(0) / f;
  const Eigen::Vector3d& j = p.inertia_diagonal;
  for (int i = 0; i < 3; ++i) {
    a(kAttitude + i, kRates + i) = 1.0;
    a.row(kRates + i) += att.kr(i) / j(i) * theta_d.row(i);
    a(kRates + i, kAttitude + i) -= att.kr(i) / j(i);
    a(kRates + i, kRates + i) -= att.komega(i) / j(i);
  }
  return a;
}

Eigen::MatrixXd MismatchedClosedLoopMatrix(const PositionGains& k, const FullLoopParameters& p) {
  using Q = ClosedLoopState;
  if (!(p.quadrotor_mass > 0.0) || !(p.assumed_quadrotor_mass > 0.0) || !(p.cable_length > 0.0) ||
      !(p.assumed_cable_length > 0.0)) {
    throw std::invalid_argument("MismatchedClosedLoopMatrix: masses and lengths must be > 0");
  }
  const double l = p.cable_length, g = p.gravity, mp = p.payload_mass;
  const Matrix10d a2_hat = ClosedLoopMatrix(k, p.assumed_cable_length, g);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(Q::kSize, Q::kSize);
  a.block(Q::kPositionError, Q::kVelocityError, 3, 3).setIdentity();
  a.block(Q::kSwingAngle, Q::kSwingRate, 2, 2).setIdentity();
  const Eigen::MatrixXd acc = (p.assumed_quadrotor_mass / p.quadrotor_mass) *
                              a2_hat.block(Q::kVelocityError, 0, 2, Q::kSize);
  a.middleRows(Q::kVelocityError, 2) = acc;
  // Residual cable pull (m_p/m_q)(g − (g + u_z*)) n_h, n_h = (β, −α) (see FullHoverLoopMatrix).
  const double residual = mp / p.quadrotor_mass *
                          (g - g * (p.quadrotor_mass + mp) / (p.assumed_quadrotor_mass + mp));
  a(Q::kVelocityError + 0, Q::kSwingAngle + 1) += residual;
  a(Q::kVelocityError + 1, Q::kSwingAngle + 0) -= residual;
  const double vertical_scale = (p.assumed_quadrotor_mass + mp) / (p.quadrotor_mass + mp);
  a(Q::kVelocityError + 2, Q::kPositionError + 2) = -vertical_scale * k.kpq(2);
  a(Q::kVelocityError + 2, Q::kVelocityError + 2) = -vertical_scale * k.kdq(2);
  a.row(Q::kSwingRate + 0) = a.row(Q::kVelocityError + 1) / l;
  a.row(Q::kSwingRate + 1) = -a.row(Q::kVelocityError + 0) / l;
  a(Q::kSwingRate + 0, Q::kSwingAngle + 0) -= g / l;
  a(Q::kSwingRate + 1, Q::kSwingAngle + 1) -= g / l;
  return a;
}

double MinimumAttitudeBandwidth(const PositionGains& k, FullLoopParameters p, double margin,
                                double max_frequency) {
  auto pass = [&](double w) {
    p.attitude_frequency = w;
    return Stable(k, p, margin);
  };
  if (!pass(max_frequency)) return kNaN;
  constexpr int kScan = 400;
  const double ratio = std::pow(max_frequency, 1.0 / kScan);
  double last_pass = max_frequency;
  for (double w = max_frequency / ratio; w >= 1.0 * (1 - 1e-12); w /= ratio) {
    if (!pass(w)) return Bisect(last_pass, w, pass);
    last_pass = w;
  }
  return last_pass;
}

ToleratedRange CableLengthRange(const PositionGains& k, const FullLoopParameters& p,
                                double margin) {
  return Range(p.cable_length, [&](double l) {
    FullLoopParameters q = p;
    q.cable_length = l;
    return Stable(k, q, margin);
  });
}

ToleratedRange QuadrotorMassRange(const PositionGains& k, const FullLoopParameters& p,
                                  double margin) {
  return Range(p.quadrotor_mass, [&](double m) {
    FullLoopParameters q = p;
    q.quadrotor_mass = m;
    return Stable(k, q, margin);
  });
}

std::vector<UncertaintyRow> ModelUncertainty(const GainSchedule& schedule,
                                             const std::vector<double>& masses,
                                             const FullLoopParameters& nominal, double margin) {
  if (!(margin >= 0.0) || !std::isfinite(margin)) {
    throw std::invalid_argument("model uncertainty: margin must be >= 0 and finite");
  }
  std::vector<UncertaintyRow> rows;
  for (double m : masses) {
    FullLoopParameters p = nominal;
    p.payload_mass = m;
    const PositionGains k = schedule.Evaluate(m);
    UncertaintyRow r;
    r.payload_mass = m;
    r.abscissa = SpectralAbscissa(FullHoverLoopMatrix(k, p));
    r.min_attitude_frequency = MinimumAttitudeBandwidth(k, p, margin);
    r.cable_length = CableLengthRange(k, p, margin);
    r.quadrotor_mass = QuadrotorMassRange(k, p, margin);
    rows.push_back(r);
  }
  return rows;
}

std::string FormatUncertaintyText(const std::vector<UncertaintyRow>& rows,
                                  const FullLoopParameters& n, double margin) {
  std::ostringstream out;
  out << "\nModel uncertainty: the hover loop with the attitude dynamics (omega_att = "
      << StrFormat("%.4g", n.attitude_frequency)
      << " rad/s, zeta = " << StrFormat("%.3g", n.attitude_damping)
      << "), margin sigma = " << StrFormat("%.6g", margin) << " 1/s\n"
      << "  min omega_att: smallest attitude bandwidth with max Re(lambda) <= -sigma (and above)\n"
      << "  true L, true m_q: ranges kept stable while the controller assumes L = "
      << StrFormat("%.4g", n.assumed_cable_length)
      << " m, m_q = " << StrFormat("%.4g", n.assumed_quadrotor_mass)
      << " kg ((<= / +): scan end)\n";
  out << StrFormat("%10s %14s %16s %22s %22s\n", "m_p [kg]", "max Re(lam)", "min omega_att",
                   "true L [m]", "true m_q [kg]");
  for (const UncertaintyRow& r : rows) {
    out << StrFormat("%10.4g %14.5g %16.4g %22s %22s\n", r.payload_mass, r.abscissa,
                     r.min_attitude_frequency, RangeText(r.cable_length).c_str(),
                     RangeText(r.quadrotor_mass).c_str());
  }
  return out.str();
}

nlohmann::json UncertaintyToJson(const std::vector<UncertaintyRow>& rows,
                                 const FullLoopParameters& n, double margin) {
  nlohmann::json j;
  j["margin"] = margin;
  j["attitude_frequency"] = n.attitude_frequency;
  j["attitude_damping"] = n.attitude_damping;
  j["assumed_cable_length"] = n.assumed_cable_length;
  j["assumed_quadrotor_mass"] = n.assumed_quadrotor_mass;
  nlohmann::json masses = nlohmann::json::array();
  for (const UncertaintyRow& r : rows) {
    masses.push_back({{"payload_mass", r.payload_mass},
                      {"spectral_abscissa", Number(r.abscissa)},
                      {"min_attitude_frequency", Number(r.min_attitude_frequency)},
                      {"cable_length", RangeJson(r.cable_length)},
                      {"quadrotor_mass", RangeJson(r.quadrotor_mass)}});
  }
  j["masses"] = masses;
  return j;
}

}  // namespace slung
