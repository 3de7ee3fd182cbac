#include "systems/baseline/input_shaper.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace slung {
namespace {

void CheckMode(double omega, double zeta, const char* who) {
  if (!(omega > 0.0) || !std::isfinite(omega)) {
    throw std::invalid_argument(std::string(who) + ": natural frequency must be positive, got " +
                                std::to_string(omega));
  }
  if (!(zeta >= 0.0 && zeta < 1.0)) {
    throw std::invalid_argument(std::string(who) + ": damping ratio must be in [0, 1), got " +
                                std::to_string(zeta));
  }
}

// Binomial shaper of order `order` (1 = ZV, 2 = ZVD, 3 = ZVDD): the ZV sequence convolved with
// itself `order` times, which gives A_i = C(order, i) K^i / (1 + K)^order at i·T_d/2.
ShaperImpulses BinomialShaper(double omega, double zeta, int order, const char* who) {
  CheckMode(omega, zeta, who);
  const double root = std::sqrt(1.0 - zeta * zeta);
  const double k = std::exp(-zeta * std::numbers::pi / root);
  const double half_period = std::numbers::pi / (omega * root);
  ShaperImpulses s;
  double binomial = 1.0;
  const double scale = std::pow(1.0 + k, order);
  for (int i = 0; i <= order; ++i) {
    s.amplitudes.push_back(binomial * std::pow(k, i) / scale);
    s.times.push_back(i * half_period);
    binomial = binomial * (order - i) / (i + 1);
  }
  return s;
}

}  // namespace

ShaperImpulses DesignZvShaper(double omega, double zeta) {
  return BinomialShaper(omega, zeta, 1, "DesignZvShaper");
}

ShaperImpulses DesignZvdShaper(double omega, double zeta) {
  return BinomialShaper(omega, zeta, 2, "DesignZvdShaper");
}

ShaperImpulses DesignZvddShaper(double omega, double zeta) {
  return BinomialShaper(omega, zeta, 3, "DesignZvddShaper");
}

double ResidualVibration(const ShaperImpulses& impulses, double omega, double zeta) {
  CheckMode(omega, zeta, "ResidualVibration");
  if (impulses.times.empty() || impulses.times.size() != impulses.amplitudes.size()) {
    throw std::invalid_argument("ResidualVibration: need matching, non-empty impulses");
  }
  const double wd = omega * std::sqrt(1.0 - zeta * zeta);
  const double tn = impulses.times.back();
  double c = 0.0, s = 0.0;
  for (size_t i = 0; i < impulses.times.size(); ++i) {
    // e^{−ζω(t_n − t_i)} keeps the exponent non-positive for long sequences.
    const double w = impulses.amplitudes[i] * std::exp(-zeta * omega * (tn - impulses.times[i]));
    c += w * std::cos(wd * impulses.times[i]);
    s += w * std::sin(wd * impulses.times[i]);
  }
  return std::hypot(c, s);
}

double SuggestShaperSamplePeriod(const ShaperImpulses& impulses, double max_period) {
  if (!(max_period > 0.0)) {
    throw std::invalid_argument("SuggestShaperSamplePeriod: max_period must be positive");
  }
  double smallest = 0.0;
  for (double t : impulses.times) {
    if (t > 0.0 && (smallest == 0.0 || t < smallest)) smallest = t;
  }
  if (smallest == 0.0) return max_period;
  const double h = smallest / std::ceil(smallest / max_period - 1e-12);
  for (double t : impulses.times) {
    const double r = t / h;
    if (std::abs(r - std::round(r)) > 1e-6) return max_period;
  }
  return h;
}

InputShaper::InputShaper(int size, ShaperImpulses impulses, double sample_period,
                         const Eigen::VectorXd& initial_input, double start_time, std::string name)
    : LeafSystem(std::move(name)),
      size_(size),
      impulses_(std::move(impulses)),
      period_(sample_period),
      start_time_(start_time) {
  if (size < 1) throw std::invalid_argument("InputShaper: size must be >= 1");
  if (impulses_.times.empty() || impulses_.times.size() != impulses_.amplitudes.size()) {
    throw std::invalid_argument("InputShaper: need matching, non-empty amplitudes and times");
  }
  for (size_t i = 0; i < impulses_.times.size(); ++i) {
    const double t = impulses_.times[i];
    if (!std::isfinite(t) || t < 0.0 || (i > 0 && t < impulses_.times[i - 1]) ||
        !std::isfinite(impulses_.amplitudes[i])) {
      throw std::invalid_argument(
          "InputShaper: impulse times must be finite, >= 0 and ascending, amplitudes finite");
    }
  }
  if (!(sample_period > 0.0) || !std::isfinite(sample_period)) {
    throw std::invalid_argument("InputShaper: sample period must be positive");
  }
  if (!(start_time >= 0.0) || !std::isfinite(start_time)) {
    throw std::invalid_argument("InputShaper: start time must be finite and >= 0");
  }
  if (initial_input.size() != 0 && initial_input.size() != size) {
    throw std::invalid_argument("InputShaper: initial input has size " +
                                std::to_string(initial_input.size()) + ", expected " +
                                std::to_string(size));
  }
  const double longest = impulses_.times.back();
  history_ = static_cast<int>(std::ceil(longest / sample_period)) + 2;
  feedthrough_ = impulses_.times.front() < sample_period;

  Eigen::VectorXd xd = Eigen::VectorXd::Zero(kInitialInput + size + history_ * (size + 1));
  xd[kUseFirstSample] = initial_input.size() == 0 ? 1.0 : 0.0;
  if (initial_input.size() != 0) xd.segment(kInitialInput, size) = initial_input;
  DeclareDiscreteState(xd);
  DeclareVectorInputPort("u", size);
  DeclareVectorOutputPort("y", size, &InputShaper::CalcOutput,
                          feedthrough_ ? DirectFeedthrough::kYes : DirectFeedthrough::kNo);
  DeclarePeriodicDiscreteUpdateEvent(sample_period, start_time, &InputShaper::Sample);
}

void InputShaper::SetInitialInput(Context* context,
                                  const Eigen::Ref<const Eigen::VectorXd>& value) const {
  ValidateContext(*context);
  if (value.size() != size_) {
    throw std::invalid_argument("InputShaper::SetInitialInput: value of size " +
                                std::to_string(value.size()) + ", expected " +
                                std::to_string(size_));
  }
  Eigen::VectorXd& xd = context->get_mutable_discrete_state();
  xd.segment(kInitialInput, size_) = value;
  xd[kUseFirstSample] = 0.0;
}

void InputShaper::Sample(const Context& context, Eigen::VectorXd* next) const {
  const Eigen::VectorXd& u = get_input_port(0).Eval(context);
  const long count = static_cast<long>((*next)[kCount]);
  const int row = RowOffset(count);
  (*next)[row] = context.get_time();
  next->segment(row + 1, size_) = u;
  if (count == 0 && (*next)[kUseFirstSample] != 0.0) next->segment(kInitialInput, size_) = u;
  (*next)[kCount] = static_cast<double>(count + 1);
}

void InputShaper::AddDelayedInput(const Context& context, double s, double weight,
                                  Eigen::VectorXd* y) const {
  const Eigen::VectorXd& xd = context.get_discrete_state();
  const long count = static_cast<long>(xd[kCount]);
  // Instants within this tolerance of a sample count as that sample, so a shaped step jumps
  // exactly at the sampling event that coincides with an impulse time.
  const double tol = 1e-9 * period_;
  const bool use_current = feedthrough_;
  if (count == 0) {
    if (use_current && (s >= start_time_ - tol || xd[kUseFirstSample] != 0.0)) {
      *y += weight * get_input_port(0).Eval(context);
    } else {
      *y += weight * xd.segment(kInitialInput, size_);
    }
    return;
  }
  const int last = RowOffset(count - 1);
  const double t_last = xd[last];
  const double t_now = context.get_time();
  // At the start boundary itself (a delayed step arriving at this instant) the value depends on
  // the side: the left limit until the sampling event at this instant has fired, the right
  // limit after. So an integration step that ends at the event sees the old value and the step
  // that starts there the new one, and a shaped step whose impulse times are multiples of h is
  // integrated without straddling its jumps.
  const bool sampled_now = t_last >= t_now - tol;
  if (s < start_time_ - tol || (s <= start_time_ + tol && !sampled_now)) {
    *y += weight * xd.segment(kInitialInput, size_);
    return;
  }
  if (s >= t_last - tol) {
    if (!use_current) {
      *y += weight * xd.segment(last + 1, size_);
      return;
    }
    const Eigen::VectorXd& u_now = get_input_port(0).Eval(context);
    if (s >= t_now - tol) {
      *y += weight * u_now;
      return;
    }
    if (t_now - t_last <= tol) {
      *y += weight * xd.segment(last + 1, size_);
      return;
    }
    const double f = std::clamp((s - t_last) / (t_now - t_last), 0.0, 1.0);
    *y += weight * ((1.0 - f) * xd.segment(last + 1, size_) + f * u_now);
    return;
  }
  // Inside the history: samples are h apart, so the segment index follows from the time; the
  // stored times correct any rounding.
  const long oldest = std::max(0L, count - history_);
  long j = count - 1 - static_cast<long>(std::ceil((t_last - s) / period_ - 1e-9));
  j = std::clamp(j, oldest, count - 2);
  while (j > oldest && xd[RowOffset(j)] > s) --j;
  while (j < count - 2 && xd[RowOffset(j + 1)] <= s) ++j;
  const int a = RowOffset(j);
  const int b = RowOffset(j + 1);
  const double f = std::clamp((s - xd[a]) / (xd[b] - xd[a]), 0.0, 1.0);
  *y += weight * ((1.0 - f) * xd.segment(a + 1, size_) + f * xd.segment(b + 1, size_));
}

void InputShaper::CalcOutput(const Context& context, Eigen::VectorXd* y) const {
  y->setZero();
  const double t = context.get_time();
  for (size_t i = 0; i < impulses_.times.size(); ++i) {
    AddDelayedInput(context, t - impulses_.times[i], impulses_.amplitudes[i], y);
  }
}

}  // namespace slung
