#include "systems/estimators/swing_kalman_filter.h"

#include <cmath>
#include <stdexcept>

#include "systems/plant/slung_load_dynamics.h"
#include "systems/plant/slung_load_state.h"

namespace slung {
namespace {

using Eigen::Matrix2d;
using Eigen::Vector2d;
using Eigen::Vector3d;

// Discrete state layout.
constexpr int kHeld = 0;                          // [0, 19): the "state" output
constexpr int kEstimate = SlungLoadState::kSize;  // α̂, β̂, α̂̇, β̂̇
constexpr int kCovariance = kEstimate + 4;        // per axis: P11, P12, P22
constexpr int kDiscreteSize = kCovariance + 6;

void Check(bool ok, const char* field, const char* range) {
  if (!ok) {
    throw std::invalid_argument(std::string("swing Kalman filter: ") + field + " must be " + range);
  }
}

Matrix2d LoadCovariance(const Eigen::VectorXd& d, int axis) {
  const int i = kCovariance + 3 * axis;
  Matrix2d p;
  p << d[i], d[i + 1], d[i + 1], d[i + 2];
  return p;
}

void StoreCovariance(const Matrix2d& p, int axis, Eigen::VectorXd* d) {
  const int i = kCovariance + 3 * axis;
  (*d)[i] = p(0, 0);
  (*d)[i + 1] = 0.5 * (p(0, 1) + p(1, 0));  // symmetrise away round-off
  (*d)[i + 2] = p(1, 1);
}

}  // namespace

void SwingKalmanFilterParameters::Validate() const {
  auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  Check(positive(cable_length), "cable_length", "> 0 and finite (m)");
  Check(positive(gravity), "gravity", "> 0 and finite (m/s^2)");
  Check(positive(sample_period), "sample_period", "> 0 and finite (s)");
  Check(positive(angle_std), "angle_std", "> 0 and finite (rad)");
  Check(process_noise >= 0.0 && std::isfinite(process_noise), "process_noise",
        ">= 0 and finite (rad^2/s^3)");
  Check(positive(initial_angle_std), "initial_angle_std", "> 0 and finite (rad)");
  Check(positive(initial_rate_std), "initial_rate_std", "> 0 and finite (rad/s)");
}

SwingKalmanFilter::Discretization SwingKalmanFilter::Discretize(double omega_sq, double h,
                                                                double q) {
  // C = cos ωh, S = sin(ωh)/ω, D = (1 − C)/ω², E = (h − S C)/(2ω²) = ∫₀ʰ S(τ)² dτ.
  double c, s, d, e;
  const double y = -omega_sq * h * h;
  if (std::abs(y) <= 1.0) {
    // Entire power series in y; for |y| ≤ 1 twelve terms are exact to rounding and avoid the
    // cancellation in 1 − C and h − S C as ω → 0.
    double term_c = 1.0, term_s = 1.0, term_d = 0.5, term_e = 2.0 / 6.0;
    c = s = d = e = 0.0;
    for (int j = 0; j < 12; ++j) {
      c += term_c;
      s += term_s;
      d += term_d;
      e += term_e;
      term_c *= y / ((2 * j + 1) * (2 * j + 2));
      term_s *= y / ((2 * j + 2) * (2 * j + 3));
      term_d *= y / ((2 * j + 3) * (2 * j + 4));
      term_e *= 4.0 * y / ((2 * j + 4) * (2 * j + 5));
    }
    s *= h;
    d *= h * h;
    e *= h * h * h;
  } else if (omega_sq > 0.0) {
    const double w = std::sqrt(omega_sq);
    c = std::cos(w * h);
    s = std::sin(w * h) / w;
    d = (1.0 - c) / omega_sq;
    e = (h - s * c) / (2.0 * omega_sq);
  } else {
    const double w = std::sqrt(-omega_sq);
    c = std::cosh(w * h);
    s = std::sinh(w * h) / w;
    d = (1.0 - c) / omega_sq;
    e = (h - s * c) / (2.0 * omega_sq);
  }
  Discretization result;
  result.phi << c, s, -omega_sq * s, c;
  result.gamma << d, s;
  result.q << q * e, q * 0.5 * s * s, q * 0.5 * s * s, q * 0.5 * (h + s * c);
  return result;
}

SwingKalmanFilter::SwingKalmanFilter(const SwingKalmanFilterParameters& parameters,
                                     const std::optional<Eigen::VectorXd>& initial_state,
                                     std::string name)
    : LeafSystem(std::move(name)), parameters_(parameters) {
  parameters_.Validate();
  Eigen::VectorXd d = Eigen::VectorXd::Zero(kDiscreteSize);
  if (initial_state) {
    if (initial_state->size() != SlungLoadState::kSize || !initial_state->allFinite() ||
        initial_state->segment<3>(SlungLoadState::kCableDirection).norm() == 0.0) {
      throw std::invalid_argument(
          "swing Kalman filter: the initial state must have 19 finite entries and n != 0");
    }
    d.head<SlungLoadState::kSize>() = *initial_state;
  } else {
    d.head<SlungLoadState::kSize>() = SlungLoadDynamics::MakeState(
        Vector3d::Zero(), Vector3d::Zero(), SlungLoadDynamics::SwingVector::Zero());
  }
  d.segment<4>(kEstimate) = SlungLoadDynamics::SwingFromCable(
      d.segment<3>(SlungLoadState::kCableDirection), d.segment<3>(SlungLoadState::kCableRate));
  Matrix2d p0 = Matrix2d::Zero();
  p0(0, 0) = parameters_.initial_angle_std * parameters_.initial_angle_std;
  p0(1, 1) = parameters_.initial_rate_std * parameters_.initial_rate_std;
  StoreCovariance(p0, 0, &d);
  StoreCovariance(p0, 1, &d);

  DeclareVectorInputPort("measured_state", SlungLoadState::kSize);
  DeclareVectorInputPort("acceleration", 3);
  DeclareDiscreteState(d);
  DeclareVectorOutputPort("state", SlungLoadState::kSize, &SwingKalmanFilter::CalcState,
                          DirectFeedthrough::kNo);
  DeclareVectorOutputPort("swing", 4, &SwingKalmanFilter::CalcSwing, DirectFeedthrough::kNo);
  DeclareVectorOutputPort("swing_std", 4, &SwingKalmanFilter::CalcSwingStd, DirectFeedthrough::kNo);
  DeclarePeriodicDiscreteUpdateEvent(parameters_.sample_period, parameters_.sample_period,
                                     &SwingKalmanFilter::Update);
}

void SwingKalmanFilter::Update(const Context& context, Eigen::VectorXd* next) const {
  const SwingKalmanFilterParameters& p = parameters_;
  const Eigen::VectorXd& measured = measured_state_input().Eval(context);
  const Eigen::VectorXd& accel = acceleration_input().Eval(context);
  const SlungLoadDynamics::SwingVector z =
      SlungLoadDynamics::SwingFromCable(measured.segment<3>(SlungLoadState::kCableDirection),
                                        measured.segment<3>(SlungLoadState::kCableRate));
  const double r = p.angle_std * p.angle_std;
  const double length = p.cable_length;
  const Discretization model =
      Discretize((p.gravity + accel[2]) / length, p.sample_period, p.process_noise);
  // Per axis: the input b of γ̈ = −ω² γ + b. α̈ has +a_y/L, β̈ has −a_x/L.
  const double b[2] = {accel[1] / length, -accel[0] / length};

  SlungLoadDynamics::SwingVector estimate;
  for (int axis = 0; axis < 2; ++axis) {
    Vector2d x((*next)[kEstimate + axis], (*next)[kEstimate + 2 + axis]);
    Matrix2d cov = LoadCovariance(*next, axis);
    // Measurement update with H = [1 0], in Joseph form (stays positive definite).
    const double innovation_var = cov(0, 0) + r;
    const Vector2d gain = cov.col(0) / innovation_var;
    x += gain * (z[axis] - x[0]);
    Matrix2d i_kh = Matrix2d::Identity();
    i_kh.col(0) -= gain;
    cov = i_kh * cov * i_kh.transpose() + r * gain * gain.transpose();
    // Prediction over the period just ended, to the current time.
    x = model.phi * x + model.gamma * b[axis];
    cov = model.phi * cov * model.phi.transpose() + model.q;
    estimate[axis] = x[0];
    estimate[2 + axis] = x[1];
    StoreCovariance(cov, axis, next);
  }
  next->segment<4>(kEstimate) = estimate;
  next->head<SlungLoadState::kSize>() = measured;
  Vector3d n, n_dot;
  SlungLoadDynamics::CableFromSwing(estimate, &n, &n_dot);
  next->segment<3>(kHeld + SlungLoadState::kCableDirection) = n;
  next->segment<3>(kHeld + SlungLoadState::kCableRate) = n_dot;
}

Eigen::Matrix2d SwingKalmanFilter::Covariance(const Context& context, int axis) const {
  if (axis != 0 && axis != 1) throw std::invalid_argument("swing Kalman filter: axis is 0 or 1");
  ValidateContext(context);
  return LoadCovariance(context.get_discrete_state(), axis);
}

void SwingKalmanFilter::CalcState(const Context& context, Eigen::VectorXd* value) const {
  *value = context.get_discrete_state().segment<SlungLoadState::kSize>(kHeld);
}

void SwingKalmanFilter::CalcSwing(const Context& context, Eigen::VectorXd* value) const {
  *value = context.get_discrete_state().segment<4>(kEstimate);
}

void SwingKalmanFilter::CalcSwingStd(const Context& context, Eigen::VectorXd* value) const {
  const Eigen::VectorXd& d = context.get_discrete_state();
  for (int axis = 0; axis < 2; ++axis) {
    (*value)[axis] = std::sqrt(d[kCovariance + 3 * axis]);
    (*value)[2 + axis] = std::sqrt(d[kCovariance + 3 * axis + 2]);
  }
}

std::string SwingKalmanFilter::DoCheckInvariants(const Context& context) const {
  if (!context.get_discrete_state().allFinite()) {
    return "swing Kalman filter: non-finite estimate or covariance";
  }
  return "";
}

}  // namespace slung
