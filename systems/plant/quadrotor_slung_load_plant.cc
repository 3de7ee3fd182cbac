#include "systems/plant/quadrotor_slung_load_plant.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "systems/plant/hybrid_cable.h"

namespace slung {

using Eigen::Vector3d;
using Eigen::Vector4d;
using Eigen::VectorXd;
using StateVector = SlungLoadDynamics::StateVector;

namespace {

// Tension below −kSlackTolerance·m_p·g counts as slack: the cable slackens when the tension
// falls through that level, stays taut after a snatch unless it is below it, and the taut-mode
// check allows it. The band keeps a cable at exactly zero tension (free fall, a payload held up
// by a force equal to its weight) from flipping between taut and slack on round-off.
constexpr double kSlackTolerance = 1e-9;
// A rebound slower than this after an impact is captured (the cable stays taut): without it a
// payload with e > 0 would rebound ever more weakly on the cable and chatter, m/s.
constexpr double kCaptureSpeed = 1e-3;
// The taut-cable dynamics (Eq. 1) eliminate the tension by cancelling terms of size m_p g to
// leave the vehicle's acceleration, losing about log10(m_p / m_q) of double's 16 digits. From
// ~1e8 the cable's slack/taut tests (tolerance 1e-9) misfire, from ~1e12 the tension comes out
// negative, above 2^52 the vehicle's mass vanishes in m_q + m_p and it cannot move at all.
// No vehicle carries a million times its own mass: beyond that ratio it is an input error.
constexpr double kMaxPayloadToVehicleMass = 1e6;
// A rebound that the bodies' relative acceleration would bring back to full length within
// this time is captured too: the rebounds of a snatch under a vehicle that keeps pulling come
// ever sooner, and without it they would reach the simulator's chattering limit before their
// speed fell below kCaptureSpeed, s.
constexpr double kCaptureTime = 1e-3;

Eigen::Matrix<double, QuadrotorSlungLoadPlant::kNumParameters, 1> ToVector(
    const SlungLoadParameters& p) {
  Eigen::Matrix<double, QuadrotorSlungLoadPlant::kNumParameters, 1> v;
  v << p.quadrotor_mass, p.payload_mass, p.cable_length, p.gravity, p.inertia_diagonal,
      p.cable_restitution, p.ground_height;
  return v;
}

SlungLoadParameters FromVector(const VectorXd& v) {
  SlungLoadParameters p;
  p.quadrotor_mass = v[QuadrotorSlungLoadPlant::kQuadrotorMass];
  p.payload_mass = v[QuadrotorSlungLoadPlant::kPayloadMass];
  p.cable_length = v[QuadrotorSlungLoadPlant::kCableLength];
  p.gravity = v[QuadrotorSlungLoadPlant::kGravity];
  p.inertia_diagonal = v.segment<3>(QuadrotorSlungLoadPlant::kInertiaX);
  p.cable_restitution = v[QuadrotorSlungLoadPlant::kCableRestitution];
  p.ground_height = v[QuadrotorSlungLoadPlant::kGroundHeight];
  return p;
}

// Layout of the "dynamics" cache entry (CalcDynamics).
constexpr int kQuadrotorAcceleration = SlungLoadState::kSize;
constexpr int kPayloadAcceleration = kQuadrotorAcceleration + 3;
constexpr int kTension = kPayloadAcceleration + 3;
constexpr int kDynamicsSize = kTension + 1;

// Tolerance on the payload's height above the ground and on |s| for a payload starting on it.
constexpr double kGroundTolerance = 1e-9;

VectorXd ValidatedInitialState(const std::optional<VectorXd>& initial_state,
                               const SlungLoadParameters& parameters, bool on_ground) {
  if (!initial_state && on_ground) {
    throw std::invalid_argument("QuadrotorSlungLoadPlant: a payload on the ground needs a state");
  }
  if (!initial_state) {
    return SlungLoadDynamics::MakeState(Vector3d::Zero(), Vector3d::Zero(),
                                        SlungLoadDynamics::SwingVector::Zero());
  }
  const VectorXd& x = *initial_state;
  if (x.size() != SlungLoadState::kSize) {
    throw std::invalid_argument("QuadrotorSlungLoadPlant: initial state has size " +
                                std::to_string(x.size()) + ", expected " +
                                std::to_string(SlungLoadState::kSize));
  }
  if (!x.allFinite()) {
    throw std::invalid_argument("QuadrotorSlungLoadPlant: initial state is not finite");
  }
  if (!(x.segment<3>(SlungLoadState::kCableDirection).norm() > 0.0)) {
    throw std::invalid_argument("QuadrotorSlungLoadPlant: initial cable direction is zero");
  }
  if (!(x.segment<4>(SlungLoadState::kQuaternion).norm() > 0.0)) {
    throw std::invalid_argument("QuadrotorSlungLoadPlant: initial quaternion is zero");
  }
  if (!on_ground) return SlungLoadDynamics::Normalized(x);
  const double L = parameters.cable_length;
  const double payload_z =
      x[SlungLoadState::kPosition + 2] + L * x[SlungLoadState::kCableDirection + 2];
  if (!std::isfinite(parameters.ground_height) ||
      std::abs(payload_z - parameters.ground_height) > kGroundTolerance * L ||
      x.segment<3>(SlungLoadState::kCableDirection).norm() >= 1.0) {
    throw std::invalid_argument(
        "QuadrotorSlungLoadPlant: a payload on the ground needs a finite ground height, the "
        "payload at that height and the vehicle closer to it than the cable's length");
  }
  VectorXd grounded = x;
  grounded.segment<4>(SlungLoadState::kQuaternion).normalize();
  // The payload is at rest: ṡ = (0 − v_q)/L.
  grounded.segment<3>(SlungLoadState::kCableRate) = -x.segment<3>(SlungLoadState::kVelocity) / L;
  return grounded;
}

}  // namespace

QuadrotorSlungLoadPlant::QuadrotorSlungLoadPlant(const SlungLoadParameters& parameters,
                                                 const std::optional<VectorXd>& initial_state,
                                                 std::string name, bool payload_on_ground)
    : LeafSystem(std::move(name)), default_parameters_(parameters) {
  default_parameters_.Validate();
  DeclareContinuousState(ValidatedInitialState(initial_state, parameters, payload_on_ground));
  DeclareNumericParameters(ToVector(default_parameters_));
  Eigen::Vector4d discrete = Eigen::Vector4d::Zero();
  if (payload_on_ground) {
    discrete[kMode] = static_cast<double>(CableMode::kSlack);
    discrete[kGrounded] = 1.0;
  }
  DeclareDiscreteState(discrete);
  DeclareVectorInputPort("thrust", 1);
  DeclareVectorInputPort("torque", 3);
  DeclareVectorInputPort("force_quadrotor", 3);
  DeclareVectorInputPort("force_payload", 3);
  dynamics_ = &DeclareCacheEntry("dynamics", kDynamicsSize, &QuadrotorSlungLoadPlant::CalcDynamics);
  DeclareVectorOutputPort("state", SlungLoadState::kSize, &QuadrotorSlungLoadPlant::CalcState,
                          DirectFeedthrough::kNo);
  DeclareVectorOutputPort("swing", 4, &QuadrotorSlungLoadPlant::CalcSwing, DirectFeedthrough::kNo);
  DeclareVectorOutputPort("payload", 6, &QuadrotorSlungLoadPlant::CalcPayload,
                          DirectFeedthrough::kNo);
  DeclareVectorOutputPort("acceleration", 3, &QuadrotorSlungLoadPlant::CalcAcceleration,
                          DirectFeedthrough::kYes);
  DeclareVectorOutputPort("tension", 1, &QuadrotorSlungLoadPlant::CalcTension,
                          DirectFeedthrough::kYes);
  DeclareVectorOutputPort("mode", 1, &QuadrotorSlungLoadPlant::CalcMode, DirectFeedthrough::kNo);
  DeclareVectorOutputPort("cable_taut", 1, &QuadrotorSlungLoadPlant::CalcCableTaut,
                          DirectFeedthrough::kNo);
  // Each watched only in the modes it can fire from (its guard is 1 in the others), so a taut
  // cable in the air costs the integrator's root finding one guard, not four.
  DeclareWitnessFunction("cable slackens", WitnessDirection::kPositiveThenNonPositive,
                         &QuadrotorSlungLoadPlant::SlackeningGuard,
                         &QuadrotorSlungLoadPlant::Slacken, &QuadrotorSlungLoadPlant::CanSlacken);
  DeclareWitnessFunction("cable tightens", WitnessDirection::kPositiveThenNonPositive,
                         &QuadrotorSlungLoadPlant::TighteningGuard,
                         &QuadrotorSlungLoadPlant::Tighten, &QuadrotorSlungLoadPlant::CanTighten);
  DeclareWitnessFunction("payload lands", WitnessDirection::kPositiveThenNonPositive,
                         &QuadrotorSlungLoadPlant::LandingGuard, &QuadrotorSlungLoadPlant::Land,
                         &QuadrotorSlungLoadPlant::CanLand);
  DeclareWitnessFunction("payload lifts off", WitnessDirection::kPositiveThenNonPositive,
                         &QuadrotorSlungLoadPlant::LiftOffGuard, &QuadrotorSlungLoadPlant::LiftOff,
                         &QuadrotorSlungLoadPlant::CanLiftOff);
}

QuadrotorSlungLoadPlant::CableMode QuadrotorSlungLoadPlant::mode(const Context& context) const {
  ValidateContext(context);
  if (IsGrounded(context))
    return IsSlack(context) ? CableMode::kOnGroundSlack : CableMode::kOnGroundTaut;
  return IsSlack(context) ? CableMode::kSlack : CableMode::kTaut;
}

int QuadrotorSlungLoadPlant::impacts(const Context& context) const {
  ValidateContext(context);
  return static_cast<int>(context.get_discrete_state()[kImpacts]);
}

double QuadrotorSlungLoadPlant::dissipated_energy(const Context& context) const {
  ValidateContext(context);
  return context.get_discrete_state()[kDissipatedEnergy];
}

bool QuadrotorSlungLoadPlant::IsBelowSlackLevel(const Context& context) const {
  const VectorXd& p = context.get_numeric_parameters();
  return tension_output().Eval(context)[0] < -kSlackTolerance * p[kPayloadMass] * p[kGravity];
}

bool QuadrotorSlungLoadPlant::CanSlacken(const Context& context) const { return !IsSlack(context); }

bool QuadrotorSlungLoadPlant::CanTighten(const Context& context) const { return IsSlack(context); }

bool QuadrotorSlungLoadPlant::CanLand(const Context& context) const {
  return !IsGrounded(context) && std::isfinite(context.get_numeric_parameters()[kGroundHeight]);
}

bool QuadrotorSlungLoadPlant::CanLiftOff(const Context& context) const {
  return IsGrounded(context) && !IsSlack(context);
}

double QuadrotorSlungLoadPlant::SlackeningGuard(const Context& context) const {
  if (!CanSlacken(context)) return 1.0;
  const VectorXd& p = context.get_numeric_parameters();
  return tension_output().Eval(context)[0] / (p[kPayloadMass] * p[kGravity]) + kSlackTolerance;
}

double QuadrotorSlungLoadPlant::TighteningGuard(const Context& context) const {
  if (!CanTighten(context)) return 1.0;
  const StateVector x = context.get_continuous_state();
  return 1.0 - HybridCable::RelativeDistanceSquared(x);
}

void QuadrotorSlungLoadPlant::Slacken(Context* context) const {
  const StateVector x = context->get_continuous_state();
  context->SetContinuousState(SlungLoadDynamics::Normalized(x));
  context->get_mutable_discrete_state()[kMode] = static_cast<double>(CableMode::kSlack);
}

void QuadrotorSlungLoadPlant::Tighten(Context* context) const {
  const SlungLoadParameters p = FromVector(context->get_numeric_parameters());
  StateVector x = context->get_continuous_state();
  const double e = p.cable_restitution;
  // The radial speed, to decide on capture before applying the impact.
  const Vector3d n = x.segment<3>(SlungLoadState::kCableDirection).normalized();
  const double v_r = p.cable_length * n.dot(x.segment<3>(SlungLoadState::kCableRate));
  double restitution = (e * v_r < kCaptureSpeed) ? 0.0 : e;
  if (restitution > 0.0 && !IsGrounded(*context)) {
    // A rebound of speed e v_r against a separating relative acceleration a_r returns after
    // 2 e v_r / a_r.
    const VectorXd& free = dynamics_->Eval(*context);
    const double a_r =
        n.dot(free.segment<3>(kPayloadAcceleration) - free.segment<3>(kQuadrotorAcceleration));
    if (2.0 * e * v_r < kCaptureTime * a_r) restitution = 0.0;
  }
  Eigen::VectorXd& xd = context->get_mutable_discrete_state();
  if (IsGrounded(*context)) {
    // The snatch lifts the payload off when the free impact gives it an upward speed above the
    // capture speed; else the ground holds it and the impact is the vehicle's alone (μ = m_q).
    StateVector lifted = x;
    const HybridCable::Impact impact = HybridCable::ApplyImpact(p, restitution, &lifted);
    const double up = lifted[SlungLoadState::kVelocity + 2] +
                      p.cable_length * lifted[SlungLoadState::kCableRate + 2];
    xd[kImpacts] += 1.0;
    if (up > kCaptureSpeed) {
      xd[kDissipatedEnergy] += impact.dissipated_energy;
      xd[kGrounded] = 0.0;
      x = lifted;
    } else {
      const Vector3d dv = (1.0 + restitution) * v_r * n;
      x.segment<3>(SlungLoadState::kVelocity) += dv;
      x.segment<3>(SlungLoadState::kCableRate) -= dv / p.cable_length;
      xd[kDissipatedEnergy] +=
          0.5 * p.quadrotor_mass * (1.0 - restitution * restitution) * v_r * v_r;
      context->SetContinuousState(x);
      if (restitution == 0.0) SettleOnGround(context);
      return;
    }
  } else {
    const HybridCable::Impact impact = HybridCable::ApplyImpact(p, restitution, &x);
    xd[kImpacts] += 1.0;
    xd[kDissipatedEnergy] += impact.dissipated_energy;
  }
  if (restitution > 0.0) {
    context->SetContinuousState(x);
    return;
  }
  // The cable is taut afterwards only if it then pulls; else the bodies drift back together.
  context->SetContinuousState(HybridCable::ToTaut(x));
  xd[kMode] = static_cast<double>(CableMode::kTaut);
  if (IsBelowSlackLevel(*context)) {
    context->get_mutable_discrete_state()[kMode] = static_cast<double>(CableMode::kSlack);
  }
}

double QuadrotorSlungLoadPlant::LandingGuard(const Context& context) const {
  const VectorXd& p = context.get_numeric_parameters();
  if (!CanLand(context)) return 1.0;
  const auto x = context.get_continuous_state();
  const double payload_z =
      x[SlungLoadState::kPosition + 2] + p[kCableLength] * x[SlungLoadState::kCableDirection + 2];
  return (payload_z - p[kGroundHeight]) / p[kCableLength];
}

double QuadrotorSlungLoadPlant::LiftOffGuard(const Context& context) const {
  if (!CanLiftOff(context)) return 1.0;
  const SlungLoadParameters p = FromVector(context.get_numeric_parameters());
  const StateVector x = context.get_continuous_state();
  const double tension = tension_output().Eval(context)[0];
  return HybridCable::NormalForce(p, x, tension, force_payload_input().Eval(context)) /
         (p.payload_mass * p.gravity);
}

void QuadrotorSlungLoadPlant::Land(Context* context) const {
  const SlungLoadParameters p = FromVector(context->get_numeric_parameters());
  StateVector x = context->get_continuous_state();
  if (!IsSlack(*context)) x = SlungLoadDynamics::Normalized(x);
  const double L = p.cable_length;
  // The ground stops the payload (inelastic, held by friction): its kinetic energy is lost.
  const Vector3d v_l =
      x.segment<3>(SlungLoadState::kVelocity) + L * x.segment<3>(SlungLoadState::kCableRate);
  Eigen::VectorXd& xd = context->get_mutable_discrete_state();
  xd[kDissipatedEnergy] += 0.5 * p.payload_mass * v_l.squaredNorm();
  xd[kGrounded] = 1.0;
  x.segment<3>(SlungLoadState::kCableRate) = -x.segment<3>(SlungLoadState::kVelocity) / L;
  if (IsSlack(*context)) {
    context->SetContinuousState(x);
    return;
  }
  // A taut cable: a vehicle moving away from the stopped payload is stopped radially by it.
  const Vector3d n = x.segment<3>(SlungLoadState::kCableDirection);
  const double v_r = L * n.dot(x.segment<3>(SlungLoadState::kCableRate));
  if (v_r >= 0.0) {
    const Vector3d dv = v_r * n;
    x.segment<3>(SlungLoadState::kVelocity) += dv;
    x.segment<3>(SlungLoadState::kCableRate) -= dv / L;
    xd[kDissipatedEnergy] += 0.5 * p.quadrotor_mass * v_r * v_r;
    if (v_r > 0.0) xd[kImpacts] += 1.0;
    context->SetContinuousState(x);
    SettleOnGround(context);
    return;
  }
  context->SetContinuousState(x);
  xd[kMode] = static_cast<double>(CableMode::kSlack);
}

void QuadrotorSlungLoadPlant::LiftOff(Context* context) const {
  context->get_mutable_discrete_state()[kGrounded] = 0.0;
  context->SetContinuousState(SlungLoadDynamics::Normalized(context->get_continuous_state()));
  if (IsBelowSlackLevel(*context)) {
    context->get_mutable_discrete_state()[kMode] = static_cast<double>(CableMode::kSlack);
  }
}

void QuadrotorSlungLoadPlant::SettleOnGround(Context* context) const {
  context->SetContinuousState(SlungLoadDynamics::Normalized(context->get_continuous_state()));
  Eigen::VectorXd& xd = context->get_mutable_discrete_state();
  xd[kMode] = static_cast<double>(CableMode::kTaut);
  if (IsBelowSlackLevel(*context)) {
    context->get_mutable_discrete_state()[kMode] = static_cast<double>(CableMode::kSlack);
  }
}

SlungLoadParameters QuadrotorSlungLoadPlant::GetParameters(const Context& context) const {
  ValidateContext(context);
  return FromVector(context.get_numeric_parameters());
}

void QuadrotorSlungLoadPlant::SetParameters(Context* context,
                                            const SlungLoadParameters& parameters) const {
  ValidateContext(*context);
  parameters.Validate();
  context->get_mutable_numeric_parameters() = ToVector(parameters);
}

double QuadrotorSlungLoadPlant::payload_mass(const Context& context) const {
  ValidateContext(context);
  return context.get_numeric_parameters()[kPayloadMass];
}

void QuadrotorSlungLoadPlant::SetPayloadMass(Context* context, double mass) const {
  SlungLoadParameters p = GetParameters(*context);
  p.payload_mass = mass;
  SetParameters(context, p);
}

VectorXd QuadrotorSlungLoadPlant::MakeState(const Vector3d& position, double alpha, double beta,
                                            double alpha_dot, double beta_dot,
                                            const Vector4d& quaternion_wxyz) {
  return MakeState(position, Vector3d::Zero(),
                   SlungLoadDynamics::SwingVector(alpha, beta, alpha_dot, beta_dot),
                   quaternion_wxyz, Vector3d::Zero());
}

VectorXd QuadrotorSlungLoadPlant::MakeState(const Vector3d& position, const Vector3d& velocity,
                                            const SlungLoadDynamics::SwingVector& swing,
                                            const Vector4d& quaternion_wxyz,
                                            const Vector3d& angular_velocity) {
  if (!(quaternion_wxyz.norm() > 0.0) || !quaternion_wxyz.allFinite()) {
    throw std::invalid_argument("QuadrotorSlungLoadPlant::MakeState: invalid quaternion");
  }
  return SlungLoadDynamics::MakeState(position, velocity, swing, quaternion_wxyz, angular_velocity);
}

VectorXd QuadrotorSlungLoadPlant::MakeGroundState(const Vector3d& position,
                                                  const Vector3d& velocity, double cable_length,
                                                  double ground_height) {
  const double height = position.z() - ground_height;
  if (!(height > 0.0 && height < cable_length) || !velocity.allFinite()) {
    throw std::invalid_argument(
        "QuadrotorSlungLoadPlant::MakeGroundState: the vehicle must be above the ground and "
        "closer to it than the cable's length");
  }
  VectorXd x =
      SlungLoadDynamics::MakeState(position, velocity, SlungLoadDynamics::SwingVector::Zero());
  x.segment<3>(SlungLoadState::kCableDirection) = Vector3d(0.0, 0.0, -height / cable_length);
  x.segment<3>(SlungLoadState::kCableRate) = -velocity / cable_length;
  return x;
}

void QuadrotorSlungLoadPlant::CalcDynamics(const Context& context, VectorXd* packed) const {
  const SlungLoadParameters p = FromVector(context.get_numeric_parameters());
  const StateVector x = context.get_continuous_state();
  SlungLoadInput u;
  u.thrust = thrust_input().Eval(context)[0];
  u.torque.setZero();
  u.force_quadrotor = force_quadrotor_input().Eval(context);
  u.force_payload = force_payload_input().Eval(context);
  SlungLoadEvaluation result;
  if (IsGrounded(context)) {
    HybridCable::EvaluateGrounded(p, x, u, !IsSlack(context), &result);
  } else if (IsSlack(context)) {
    HybridCable::EvaluateSlack(p, x, u, &result);
  } else {
    SlungLoadDynamics::Evaluate(p, x, u, &result);
  }
  packed->head<SlungLoadState::kSize>() = result.derivative;
  packed->segment<3>(kQuadrotorAcceleration) = result.quadrotor_acceleration;
  packed->segment<3>(kPayloadAcceleration) = result.payload_acceleration;
  (*packed)[kTension] = result.tension;
}

void QuadrotorSlungLoadPlant::DoCalcTimeDerivatives(const Context& context,
                                                    Eigen::Ref<VectorXd> derivatives) const {
  derivatives = dynamics_->Eval(context).head<SlungLoadState::kSize>();
  const Vector3d torque = torque_input().Eval(context);
  const auto x = context.get_continuous_state();
  derivatives.segment<3>(SlungLoadState::kAngularVelocity) = SlungLoadDynamics::AngularAcceleration(
      context.get_numeric_parameters().segment<3>(kInertiaX),
      x.segment<3>(SlungLoadState::kAngularVelocity), torque);
}

std::string QuadrotorSlungLoadPlant::DoCheckInvariants(const Context& context) const {
  const auto x = context.get_continuous_state();
  if (!x.allFinite()) {
    std::ostringstream message;
    message << "state is not finite: [" << x.transpose() << "]";
    return message.str();
  }
  const double mq = context.get_numeric_parameters()[kQuadrotorMass];
  const double mp = context.get_numeric_parameters()[kPayloadMass];
  if (mp > kMaxPayloadToVehicleMass * mq) {
    std::ostringstream message;
    message << "the payload mass " << mp << " kg is more than " << kMaxPayloadToVehicleMass
            << " times the vehicle's " << mq
            << " kg: the dynamics lose all precision at this ratio (the vehicle's acceleration "
               "is a difference of terms of size m_p g)";
    return message.str();
  }
  const double ground = context.get_numeric_parameters()[kGroundHeight];
  const double length = context.get_numeric_parameters()[kCableLength];
  if (!IsGrounded(context) && std::isfinite(ground) &&
      x[SlungLoadState::kPosition + 2] + length * x[SlungLoadState::kCableDirection + 2] <
          ground - 1e-6 * length) {
    return "the payload is below the ground: a missed \"payload lands\" event";
  }
  if (IsSlack(context)) {
    const double excess = x.segment<3>(SlungLoadState::kCableDirection).norm() - 1.0;
    if (excess > 1e-6) {
      std::ostringstream message;
      message << "the slack payload is beyond the cable's length (" << excess
              << " L too far): a missed \"cable tightens\" event";
      return message.str();
    }
    return {};
  }
  // Through the (cached) output port, so a logger reading the tension shares the work.
  const double tension = tension_output().Eval(context)[0];
  const double g = context.get_numeric_parameters()[kGravity];
  if (!std::isfinite(tension)) {
    return "plant '" + name() + "': cable tension is not finite (non-finite input?)";
  }
  if (tension < -kSlackTolerance * mp * g) {
    std::ostringstream message;
    message << "plant '" << name() << "': cable tension is negative (T = " << tension
            << " N) while the cable is taut: the cable would go slack without its "
               "\"cable slackens\" event (e.g. a slack cable in the initial state)";
    return message.str();
  }
  return {};
}

void QuadrotorSlungLoadPlant::CalcState(const Context& context, VectorXd* value) const {
  const StateVector x = context.get_continuous_state();
  *value = IsSlack(context) || IsGrounded(context) ? HybridCable::DirectionView(x)
                                                   : SlungLoadDynamics::Normalized(x);
}

void QuadrotorSlungLoadPlant::CalcSwing(const Context& context, VectorXd* value) const {
  if (IsSlack(context) || IsGrounded(context)) {
    const StateVector view = HybridCable::DirectionView(context.get_continuous_state());
    *value = SlungLoadDynamics::SwingFromCable(view.segment<3>(SlungLoadState::kCableDirection),
                                               view.segment<3>(SlungLoadState::kCableRate));
    return;
  }
  const auto x = context.get_continuous_state();
  *value = SlungLoadDynamics::SwingFromCable(x.segment<3>(SlungLoadState::kCableDirection),
                                             x.segment<3>(SlungLoadState::kCableRate));
}

void QuadrotorSlungLoadPlant::CalcPayload(const Context& context, VectorXd* value) const {
  const StateVector raw = context.get_continuous_state();
  const StateVector x =
      IsSlack(context) || IsGrounded(context) ? raw : SlungLoadDynamics::Normalized(raw);
  const double length = context.get_numeric_parameters()[kCableLength];
  value->head<3>() = x.segment<3>(SlungLoadState::kPosition) +
                     length * x.segment<3>(SlungLoadState::kCableDirection);
  value->tail<3>() =
      x.segment<3>(SlungLoadState::kVelocity) + length * x.segment<3>(SlungLoadState::kCableRate);
}

void QuadrotorSlungLoadPlant::CalcAcceleration(const Context& context, VectorXd* value) const {
  *value = dynamics_->Eval(context).segment<3>(kQuadrotorAcceleration);
}

void QuadrotorSlungLoadPlant::CalcMode(const Context& context, VectorXd* value) const {
  (*value)[0] = static_cast<double>(mode(context));
}

void QuadrotorSlungLoadPlant::CalcCableTaut(const Context& context, VectorXd* value) const {
  (*value)[0] = IsSlack(context) ? 0.0 : 1.0;
}

void QuadrotorSlungLoadPlant::CalcTension(const Context& context, VectorXd* value) const {
  (*value)[0] = dynamics_->Eval(context)[kTension];
}

}  // namespace slung
