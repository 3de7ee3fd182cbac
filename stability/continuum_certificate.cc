#include "stability/continuum_certificate.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "common/string_format.h"
#include "stability/bernstein_bound.h"
#include "systems/controllers/knot_gain_schedule.h"
#include "systems/controllers/paper_gain_schedule.h"

namespace slung {
namespace {

using Poly = IntervalPolynomial;

nlohmann::json Number(double x) {
  if (!std::isfinite(x)) return nullptr;
  return x;
}

void Validate(const ContinuumOptions& o) {
  auto finite = [](double x) { return std::isfinite(x); };
  if (!finite(o.mass_min) || !finite(o.mass_max) || o.mass_min < 0.0) {
    throw std::invalid_argument("continuum: masses must be finite and >= 0 kg");
  }
  if (!(o.mass_max >= o.mass_min)) {
    throw std::invalid_argument("continuum: end of the mass interval must be >= its start");
  }
  if (!(o.cable_length > 0.0) || !finite(o.cable_length)) {
    throw std::invalid_argument("continuum: cable length must be > 0");
  }
  if (!(o.gravity > 0.0) || !finite(o.gravity)) {
    throw std::invalid_argument("continuum: gravity must be > 0");
  }
  if (!(o.margin >= 0.0) || !finite(o.margin)) {
    throw std::invalid_argument("continuum: margin must be >= 0 and finite");
  }
  if (!(o.band_resolution > 0.0) || !finite(o.band_resolution)) {
    throw std::invalid_argument("continuum: band resolution must be > 0");
  }
}

std::vector<Poly> Constant(const PositionGainVector& v) {
  std::vector<Poly> g;
  for (int i = 0; i < 10; ++i) g.emplace_back(Interval(v(i)));
  return g;
}

std::vector<Poly> PaperPiece(double lo, double hi) {
  // Table 2 as printed: K_pq = (1, 1, 6), K_dq = 0.6 (5 − m) (x, y), 7 (z), K_pL = 16m/5, K_dL =
  // 2m.
  const Poly m = Poly::Affine(Interval(lo), Interval(hi) - Interval(lo));
  const Poly kdq = Poly(Interval::Quotient(6.0, 10.0)) * (Poly(Interval(5.0)) - m);
  const Poly kpl = Poly(Interval::Quotient(16.0, 5.0)) * m;
  const Poly kdl = Poly(Interval(2.0)) * m;
  return {Poly(1.0), Poly(1.0), Poly(6.0), kdq, kdq, Poly(7.0), kpl, kpl, kdl, kdl};
}

std::vector<Poly> KnotPiece(const KnotGainSchedule& k, double lo, double hi) {
  const auto& knots = k.knots();
  const size_t n = knots.size();
  if (n == 1 || hi <= knots.front().mass) return Constant(ToVector(knots.front().gains));
  if (lo >= knots.back().mass) return Constant(ToVector(knots.back().gains));
  size_t i = 0;
  while (i + 2 < n && knots[i + 1].mass <= lo) ++i;
  const double m0 = knots[i].mass, m1 = knots[i + 1].mass;
  if (lo < m0 || hi > m1) {
    throw std::invalid_argument("continuum: piece [" + StrFormat("%.17g", lo) + ", " +
                                StrFormat("%.17g", hi) + "] crosses a knot");
  }
  // t = (m − m_i)/h on the knot interval, m = lo + (hi − lo)s.
  const Interval h = Interval(m1) - Interval(m0);
  const Poly t = Poly::Affine((Interval(lo) - Interval(m0)) / h, (Interval(hi) - Interval(lo)) / h);
  const PositionGainVector v0 = ToVector(knots[i].gains), v1 = ToVector(knots[i + 1].gains);
  std::vector<Poly> g;
  if (k.interpolation() == KnotGainSchedule::Interpolation::kPiecewiseLinear) {
    for (int c = 0; c < 10; ++c) g.push_back(Poly(v0(c)) + Poly(Interval(v1(c)) - v0(c)) * t);
    return g;
  }
  // Cubic Hermite basis (h00, h10, h01, h11) in t, as in KnotGainSchedule::Evaluate.
  const Poly t2 = t * t, t3 = t2 * t;
  const Poly h00 = Poly(2.0) * t3 - Poly(3.0) * t2 + Poly(1.0);
  const Poly h10 = t3 - Poly(2.0) * t2 + t;
  const Poly h01 = Poly(3.0) * t2 - Poly(2.0) * t3;
  const Poly h11 = t3 - t2;
  const PositionGainVector s0 = k.slopes()[i], s1 = k.slopes()[i + 1];
  for (int c = 0; c < 10; ++c) {
    g.push_back(h00 * Poly(v0(c)) + h10 * Poly(h * Interval(s0(c))) + h01 * Poly(v1(c)) +
                h11 * Poly(h * Interval(s1(c))));
  }
  return g;
}

}  // namespace

std::vector<std::pair<double, double>> SchedulePieces(const GainSchedule& schedule, double lo,
                                                      double hi) {
  std::vector<double> cuts{lo};
  if (const auto* k = dynamic_cast<const KnotGainSchedule*>(&schedule)) {
    for (const GainKnot& knot : k->knots()) {
      if (knot.mass > lo && knot.mass < hi) cuts.push_back(knot.mass);
    }
  }
  cuts.push_back(hi);
  std::vector<std::pair<double, double>> pieces;
  for (size_t i = 0; i + 1 < cuts.size(); ++i) pieces.emplace_back(cuts[i], cuts[i + 1]);
  return pieces;
}

namespace {

std::string TypeOf(const GainSchedule& schedule) {
  if (dynamic_cast<const PaperGainSchedule*>(&schedule)) return "paper";
  if (const auto* k = dynamic_cast<const KnotGainSchedule*>(&schedule)) {
    return k->interpolation() == KnotGainSchedule::Interpolation::kPiecewiseLinear
               ? "knots (linear)"
               : "knots (monotone cubic)";
  }
  throw std::invalid_argument("continuum: unsupported schedule type \"" + schedule.description() +
                              "\" (expected paper or knots)");
}

// The Hurwitz conditions of λ⁴ + a3λ³ + a2λ² + a1λ + a0 at λ = μ − σ.
void SwingConditions(const Poly& k, const Poly& d, const Poly& kl, const Poly& dl, Interval w,
                     double sigma, std::vector<Poly>* out) {
  const Poly a3 = d + dl, a2 = k + kl + Poly(w), a1 = Poly(w) * d, a0 = Poly(w) * k;
  const Interval s(sigma), s2 = s * s, s3 = s2 * s, s4 = s3 * s;
  const Poly b3 = a3 - Poly(Interval(4.0) * s);
  const Poly b2 = a2 - Poly(Interval(3.0) * s) * a3 + Poly(Interval(6.0) * s2);
  const Poly b1 =
      a1 - Poly(Interval(2.0) * s) * a2 + Poly(Interval(3.0) * s2) * a3 - Poly(Interval(4.0) * s3);
  const Poly b0 = a0 - Poly(s) * a1 + Poly(s2) * a2 - Poly(s3) * a3 + Poly(s4);
  out->push_back(b3);
  out->push_back(b2);
  out->push_back(b1);
  out->push_back(b0);
  out->push_back(b3 * b2 - b1);
  out->push_back(b3 * b2 * b1 - b1 * b1 - b3 * b3 * b0);
}

const char* const kSwingNames[6] = {"a3", "a2",         "a1",
                                    "a0", "a3*a2 - a1", "a3*a2*a1 - a1^2 - a3^2*a0"};
const char* const kSwingExpressions[6] = {
    "b3 = a3 - 4 sigma",
    "b2 = a2 - 3 sigma a3 + 6 sigma^2",
    "b1 = a1 - 2 sigma a2 + 3 sigma^2 a3 - 4 sigma^3",
    "b0 = a0 - sigma a1 + sigma^2 a2 - sigma^3 a3 + sigma^4",
    "b3 b2 - b1",
    "b3 b2 b1 - b1^2 - b3^2 b0",
};

std::vector<std::pair<std::string, std::string>> ConditionNames() {
  std::vector<std::pair<std::string, std::string>> names;
  for (const char* block : {"x-beta", "y-alpha"}) {
    for (int i = 0; i < 6; ++i) {
      names.emplace_back(std::string(block) + ": " + kSwingNames[i], kSwingExpressions[i]);
    }
  }
  names.emplace_back("z: a1", "b1 = kdq_z - 2 sigma");
  names.emplace_back("z: a0", "b0 = kpq_z - sigma kdq_z + sigma^2");
  return names;
}

void AddBands(const Poly& p, double lo, double hi, double resolution,
              std::vector<MassBand>* bands) {
  const double width = hi - lo;
  const double s_resolution = width > 0.0 ? resolution / width : 1.0;
  for (const NonPositiveBand& b : NonPositiveBands(p, s_resolution)) {
    MassBand m{lo + width * b.lo, b.hi >= 1.0 ? hi : lo + width * b.hi, b.proven};
    if (!bands->empty() && bands->back().hi >= m.lo) {
      bands->back().hi = std::max(bands->back().hi, m.hi);
      bands->back().proven = bands->back().proven || m.proven;
    } else {
      bands->push_back(m);
    }
  }
}

}  // namespace

std::vector<IntervalPolynomial> ShiftedHurwitzConditions(const std::vector<IntervalPolynomial>& g,
                                                         double cable_length, double gravity,
                                                         double margin) {
  if (g.size() < 10) throw std::invalid_argument("ShiftedHurwitzConditions: need 10 gains");
  const Interval w = Interval(gravity) / Interval(cable_length);
  std::vector<Poly> out;
  SwingConditions(g[0], g[3], g[7], g[9], w, margin, &out);  // x–β: K_pq,x K_dq,x K_pL,β K_dL,β
  SwingConditions(g[1], g[4], g[6], g[8], w, margin, &out);  // y–α
  const Interval s(margin);
  out.push_back(g[5] - Poly(Interval(2.0) * s));
  out.push_back(g[2] - Poly(s) * g[5] + Poly(s * s));
  return out;
}

std::vector<IntervalPolynomial> PieceGainPolynomials(const GainSchedule& schedule, double lo,
                                                     double hi) {
  if (dynamic_cast<const PaperGainSchedule*>(&schedule)) return PaperPiece(lo, hi);
  if (const auto* k = dynamic_cast<const KnotGainSchedule*>(&schedule)) {
    return KnotPiece(*k, lo, hi);
  }
  TypeOf(schedule);  // throws
  return {};
}

ContinuumCertificate CertifyContinuum(const GainSchedule& schedule,
                                      const ContinuumOptions& options) {
  Validate(options);
  ContinuumCertificate cert;
  cert.schedule = schedule.description();
  cert.schedule_type = TypeOf(schedule);
  cert.options = options;
  cert.pieces = SchedulePieces(schedule, options.mass_min, options.mass_max);
  const auto names = ConditionNames();
  cert.conditions.resize(names.size());
  for (size_t c = 0; c < names.size(); ++c) {
    cert.conditions[c].name = names[c].first;
    cert.conditions[c].expression = names[c].second;
    cert.conditions[c].minimum = Interval(INFINITY, INFINITY);
  }
  for (const auto& [lo, hi] : cert.pieces) {
    const std::vector<Poly> conditions =
        ShiftedHurwitzConditions(PieceGainPolynomials(schedule, lo, hi), options.cable_length,
                                 options.gravity, options.margin);
    for (size_t c = 0; c < conditions.size(); ++c) {
      ContinuumCondition& out = cert.conditions[c];
      const PolynomialMinimum min = BoundMinimum(conditions[c]);
      if (min.minimum.hi < out.minimum.hi) out.argmin_mass = lo + (hi - lo) * min.argmin;
      out.minimum = Interval(std::min(out.minimum.lo, min.minimum.lo),
                             std::min(out.minimum.hi, min.minimum.hi));
      if (!min.Positive())
        AddBands(conditions[c], lo, hi, options.band_resolution, &out.failing_bands);
    }
  }
  cert.pass = true;
  for (ContinuumCondition& c : cert.conditions) {
    c.pass = c.minimum.lo > 0.0;
    cert.pass = cert.pass && c.pass;
  }
  return cert;
}

std::pair<double, double> ParseMassInterval(std::string_view spec) {
  const std::string quoted = "mass interval \"" + std::string(spec) + "\": ";
  const size_t colon = spec.find(':');
  if (colon == std::string_view::npos || spec.find(':', colon + 1) != std::string_view::npos) {
    throw std::invalid_argument(quoted + "expected \"a:b\" (kg)");
  }
  auto number = [&](std::string_view field, const char* what) {
    double value = 0.0;
    const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
    if (field.empty() || ec != std::errc() || ptr != field.data() + field.size() ||
        !std::isfinite(value)) {
      throw std::invalid_argument(quoted + what + " \"" + std::string(field) +
                                  "\" is not a finite number");
    }
    return value;
  };
  const double a = number(spec.substr(0, colon), "start");
  const double b = number(spec.substr(colon + 1), "end");
  if (a < 0.0) throw std::invalid_argument(quoted + "start must be >= 0 kg");
  if (b < a) throw std::invalid_argument(quoted + "end must be >= start");
  return {a, b};
}

std::string FormatContinuumText(const ContinuumCertificate& cert) {
  std::ostringstream out;
  const ContinuumOptions& o = cert.options;
  out << "\nContinuum certificate over m_p in [" << StrFormat("%.6g", o.mass_min) << ", "
      << StrFormat("%.6g", o.mass_max) << "] kg (" << cert.schedule_type << ", "
      << cert.pieces.size() << (cert.pieces.size() == 1 ? " piece" : " pieces")
      << "), margin sigma = " << StrFormat("%.6g", o.margin) << " 1/s\n"
      << "  every eigenvalue of A2 has Re(lambda) < -sigma at every mass of the interval iff the\n"
      << "  14 Routh-Hurwitz conditions of p(mu - sigma) are > 0; each is a polynomial in m on\n"
      << "  each piece, bounded below by Bernstein coefficients in outward-rounded arithmetic\n\n";
  out << StrFormat("  %-34s %27s %12s  %s\n", "condition", "minimum in", "at m [kg]", "result");
  for (const ContinuumCondition& c : cert.conditions) {
    out << StrFormat("  %-34s [%12.6g, %12.6g] %12.6g  %s\n", c.name.c_str(), c.minimum.lo,
                     c.minimum.hi, c.argmin_mass, c.pass ? "proven > 0" : "FAIL");
  }
  for (const ContinuumCondition& c : cert.conditions) {
    for (const MassBand& b : c.failing_bands) {
      out << "  " << c.name << " (" << c.expression << ") "
          << (b.proven ? "is <= 0 in" : "is not proven > 0 in") << " m_p in ["
          << StrFormat("%.9g", b.lo) << ", " << StrFormat("%.9g", b.hi) << "] kg\n";
    }
  }
  out << "Continuum: " << (cert.pass ? "PASS" : "FAIL") << "\n";
  return out.str();
}

nlohmann::json ContinuumToJson(const ContinuumCertificate& cert) {
  nlohmann::json j;
  j["interval"] = {cert.options.mass_min, cert.options.mass_max};
  j["margin"] = cert.options.margin;
  j["band_resolution"] = cert.options.band_resolution;
  j["schedule_type"] = cert.schedule_type;
  nlohmann::json pieces = nlohmann::json::array();
  for (const auto& [lo, hi] : cert.pieces) pieces.push_back({lo, hi});
  j["pieces"] = pieces;
  j["pass"] = cert.pass;
  nlohmann::json conditions = nlohmann::json::array();
  for (const ContinuumCondition& c : cert.conditions) {
    nlohmann::json bands = nlohmann::json::array();
    for (const MassBand& b : c.failing_bands) {
      bands.push_back({{"lo", b.lo}, {"hi", b.hi}, {"proven", b.proven}});
    }
    conditions.push_back({{"name", c.name},
                          {"expression", c.expression},
                          {"minimum",
                           {{"lower", Number(c.minimum.lo)},
                            {"upper", Number(c.minimum.hi)},
                            {"mass", c.argmin_mass}}},
                          {"pass", c.pass},
                          {"failing_bands", bands}});
  }
  j["conditions"] = conditions;
  return j;
}

}  // namespace slung
