#include "stability/stability_certificate.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "common/string_format.h"
#include "stability/disturbance_closed_loop.h"

namespace slung {
namespace {

nlohmann::json Number(double x) {
  if (!std::isfinite(x)) return nullptr;
  return x;
}

void ValidateOptions(const CertificateOptions& o) {
  auto positive = [](double x) { return x > 0.0 && std::isfinite(x); };
  if (!positive(o.cable_length))
    throw std::invalid_argument("certificate: cable length must be > 0");
  if (!positive(o.gravity)) throw std::invalid_argument("certificate: gravity must be > 0");
  if (!positive(o.quadrotor_mass)) {
    throw std::invalid_argument("certificate: quadrotor mass must be > 0");
  }
  if (!(o.margin >= 0.0) || !std::isfinite(o.margin)) {
    throw std::invalid_argument("certificate: margin must be >= 0 and finite");
  }
}

double ParseNumber(std::string_view field, std::string_view what, std::string_view spec) {
  double value = 0.0;
  const char* begin = field.data();
  const char* end = field.data() + field.size();
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (field.empty() || ec != std::errc() || ptr != end || !std::isfinite(value)) {
    throw std::invalid_argument("mass range \"" + std::string(spec) + "\": " + std::string(what) +
                                " \"" + std::string(field) + "\" is not a finite number");
  }
  return value;
}

}  // namespace

StabilityCertificate CertifyGainSchedule(const GainSchedule& schedule,
                                         const std::vector<double>& masses,
                                         const CertificateOptions& options) {
  ValidateOptions(options);
  if (masses.empty()) throw std::invalid_argument("certificate: no payload masses given");
  StabilityCertificate cert;
  cert.schedule = schedule.description();
  cert.options = options;
  cert.pass = true;
  LinearModelParameters model;
  model.quadrotor_mass = options.quadrotor_mass;
  model.cable_length = options.cable_length;
  model.gravity = options.gravity;
  for (double m : masses) {
    if (!(m >= 0.0) || !std::isfinite(m)) {
      throw std::invalid_argument("certificate: payload mass " + StrFormat("%.6g", m) +
                                  " must be non-negative and finite");
    }
    MassCertificate c;
    c.payload_mass = m;
    c.gains = schedule.Evaluate(m);
    const Eigen::MatrixXd a =
        options.disturbance_adaptive
            ? Eigen::MatrixXd(
                  DisturbanceAdaptiveClosedLoopMatrix(c.gains, m, model, options.disturbance))
            : Eigen::MatrixXd(ClosedLoopMatrix(c.gains, options.cable_length, options.gravity));
    Eigen::VectorXcd ev = a.eigenvalues();
    std::sort(ev.data(), ev.data() + ev.size(), [](const auto& x, const auto& y) {
      return x.real() != y.real() ? x.real() > y.real() : x.imag() > y.imag();
    });
    c.eigenvalues = ev;
    c.spectral_abscissa = ev(0).real();
    c.conditions = options.disturbance_adaptive
                       ? DisturbanceAdaptiveConditions(c.gains, m, model, options.disturbance)
                       : RouthHurwitzConditions(c.gains, options.cable_length, options.gravity);
    c.routh_hurwitz_pass = AllConditionsPass(c.conditions);
    c.lyapunov = SolveContinuousLyapunov(a);
    c.lyapunov.p.resize(0, 0);
    c.estimator_spectral_abscissa =
        SpectralAbscissa(AugmentedClosedLoopMatrix(c.gains, m, model, EstimatorSign::kCorrected));
    c.pass = c.routh_hurwitz_pass && c.spectral_abscissa <= -options.margin;
    cert.pass = cert.pass && c.pass;
    cert.masses.push_back(std::move(c));
  }
  return cert;
}

std::string FormatCertificateText(const StabilityCertificate& cert) {
  std::ostringstream out;
  const bool adaptive = cert.options.disturbance_adaptive;
  if (adaptive) {
    const DisturbanceEstimatorParameters& d = cert.options.disturbance;
    out << "Stability certificate of the disturbance-adaptive linear closed loop (A2 with m_hat "
           "and delta_hat, 14 states; docs/disturbance.md)\n"
        << "  rate c = [" << StrFormat("%.6g, %.6g, %.6g", d.rate.x(), d.rate.y(), d.rate.z())
        << "] 1/s, leakage sigma = ["
        << StrFormat("%.6g, %.6g, %.6g", d.leakage.x(), d.leakage.y(), d.leakage.z()) << "] 1/s\n"
        << "  pass = all Hurwitz conditions of the x-beta, y-alpha quintics and the z quartic > 0 "
           "and max Re(lambda) <= -sigma; P solves A^T P + P A = -I (columns 'P2')\n"
        << "  est. loop abs. = max Re(lambda) of the 11x11 loop with the mass estimator only; "
           "informational, not part of pass\n";
  } else {
    out << "Stability certificate of the linear closed loop A2 (eq. 70)\n";
  }
  out << "  schedule: " << cert.schedule << "\n"
      << "  L = " << StrFormat("%.6g", cert.options.cable_length)
      << " m, g = " << StrFormat("%.6g", cert.options.gravity)
      << " m/s^2, margin sigma = " << StrFormat("%.6g", cert.options.margin) << " 1/s\n";
  if (!adaptive) {
    out << "  pass = all 14 Routh-Hurwitz conditions > 0 and max Re(lambda) <= -sigma\n"
        << "  P2 solves A2^T P2 + P2 A2 = -I (eq. 81); residual = ||A2^T P2 + P2 A2 + I||_F, "
           "rounding-level when P2 is exact\n"
        << "  est. loop abs. = max Re(lambda) of the 11x11 loop with the mass estimator (eq. 69) "
           "as a state; informational, not part of pass\n";
  }
  out << "\n";
  out << StrFormat("%10s %12s %6s %12s %12s %12s %14s  %s\n", "m_p [kg]", "max Re(lam)", "RH",
                   "min eig P2", "max eig P2", "residual", "est. loop abs.", "result");
  for (const auto& c : cert.masses) {
    const char* rh = c.routh_hurwitz_pass ? "ok" : "FAIL";
    if (c.lyapunov.unique) {
      out << StrFormat("%10.4g %12.5g %6s %12.5g %12.5g %12.3g %14.5g  %s\n", c.payload_mass,
                       c.spectral_abscissa, rh, c.lyapunov.min_eigenvalue,
                       c.lyapunov.max_eigenvalue, c.lyapunov.residual_norm,
                       c.estimator_spectral_abscissa, c.pass ? "PASS" : "FAIL");
    } else {
      out << StrFormat("%10.4g %12.5g %6s %38s %14.5g  %s\n", c.payload_mass, c.spectral_abscissa,
                       rh, "P2 not unique (lambda_i + lambda_j = 0)", c.estimator_spectral_abscissa,
                       c.pass ? "PASS" : "FAIL");
    }
  }
  bool any_failed_condition = false;
  for (const auto& c : cert.masses) {
    for (const auto& cond : c.conditions) {
      if (cond.pass) continue;
      if (!any_failed_condition) out << "\nFailing Routh-Hurwitz conditions:\n";
      any_failed_condition = true;
      out << "  m_p = " << StrFormat("%.6g", c.payload_mass) << ": " << cond.name << " = "
          << StrFormat("%.6g", cond.value) << " (" << cond.expression << " > 0)\n";
    }
  }
  out << "\nOverall: " << (cert.pass ? "PASS" : "FAIL") << "\n";
  return out.str();
}

nlohmann::json CertificateToJson(const StabilityCertificate& cert) {
  nlohmann::json j;
  j["schedule"] = cert.schedule;
  j["options"] = {{"cable_length", cert.options.cable_length},
                  {"gravity", cert.options.gravity},
                  {"margin", cert.options.margin},
                  {"quadrotor_mass", cert.options.quadrotor_mass}};
  if (cert.options.disturbance_adaptive) {
    const DisturbanceEstimatorParameters& d = cert.options.disturbance;
    j["options"]["controller"] = "disturbance_adaptive";
    j["options"]["rate"] = {d.rate.x(), d.rate.y(), d.rate.z()};
    j["options"]["leakage"] = {d.leakage.x(), d.leakage.y(), d.leakage.z()};
  }
  j["pass"] = cert.pass;
  nlohmann::json masses = nlohmann::json::array();
  for (const auto& c : cert.masses) {
    nlohmann::json m;
    m["payload_mass"] = c.payload_mass;
    m["gains"] = {{"kpq", {c.gains.kpq(0), c.gains.kpq(1), c.gains.kpq(2)}},
                  {"kdq", {c.gains.kdq(0), c.gains.kdq(1), c.gains.kdq(2)}},
                  {"kpl", {c.gains.kpl(0), c.gains.kpl(1)}},
                  {"kdl", {c.gains.kdl(0), c.gains.kdl(1)}},
                  {"km", c.gains.km}};
    nlohmann::json ev = nlohmann::json::array();
    for (Eigen::Index i = 0; i < c.eigenvalues.size(); ++i) {
      ev.push_back(
          {{"re", Number(c.eigenvalues(i).real())}, {"im", Number(c.eigenvalues(i).imag())}});
    }
    m["eigenvalues"] = ev;
    m["spectral_abscissa"] = Number(c.spectral_abscissa);
    nlohmann::json conds = nlohmann::json::array();
    for (const auto& cond : c.conditions) {
      conds.push_back({{"name", cond.name},
                       {"expression", cond.expression},
                       {"value", Number(cond.value)},
                       {"pass", cond.pass}});
    }
    m["routh_hurwitz"] = conds;
    m["routh_hurwitz_pass"] = c.routh_hurwitz_pass;
    m["lyapunov"] = {{"unique", c.lyapunov.unique},
                     {"min_eigenvalue", Number(c.lyapunov.min_eigenvalue)},
                     {"max_eigenvalue", Number(c.lyapunov.max_eigenvalue)},
                     {"residual_norm", Number(c.lyapunov.residual_norm)}};
    m["estimator_spectral_abscissa"] = Number(c.estimator_spectral_abscissa);
    m["pass"] = c.pass;
    masses.push_back(std::move(m));
  }
  j["masses"] = std::move(masses);
  return j;
}

std::vector<double> ParseMassRange(std::string_view spec) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t colon = spec.find(':', start);
    fields.push_back(spec.substr(start, colon == std::string_view::npos ? colon : colon - start));
    if (colon == std::string_view::npos) break;
    start = colon + 1;
  }
  const std::string quoted = "mass range \"" + std::string(spec) + "\": ";
  if (fields.size() != 1 && fields.size() != 3) {
    throw std::invalid_argument(quoted + "expected \"a:b:step\" (or a single mass \"a\")");
  }
  const double a = ParseNumber(fields[0], "start", spec);
  if (a < 0.0) throw std::invalid_argument(quoted + "start must be >= 0 kg");
  if (fields.size() == 1) return {a};
  const double b = ParseNumber(fields[1], "end", spec);
  const double step = ParseNumber(fields[2], "step", spec);
  if (b < a) throw std::invalid_argument(quoted + "end must be >= start");
  if (!(step > 0.0)) throw std::invalid_argument(quoted + "step must be > 0");
  const double intervals = (b - a) / step;
  constexpr double kMaxPoints = 100000.0;
  if (intervals + 1.0 > kMaxPoints) {
    throw std::invalid_argument(quoted + "more than 100000 masses; use a larger step");
  }
  const auto count = static_cast<std::size_t>(std::floor(intervals + 1e-9)) + 1;
  std::vector<double> masses(count);
  for (std::size_t i = 0; i < count; ++i) masses[i] = a + static_cast<double>(i) * step;
  // Snap a final point that misses b only by rounding onto b exactly.
  if (std::abs(masses.back() - b) <= 1e-9 * std::max(1.0, std::abs(b))) masses.back() = b;
  return masses;
}

}  // namespace slung
