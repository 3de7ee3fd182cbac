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

// Tension below −kSlackTolerance·m_p·g counts as slack; the margin keeps a cable that is
// exactly unloaded (free fall) from tripping on round-off.
constexpr double kSlackTolerance = 1e-9;
// A rebound slower than this after an impact is captured (the cable stays taut): without it a
// payload with e > 0 would rebound ever more weakly on the cable and chatter, m/s.
constexpr double kCaptureSpeed = 1e-3;

Eigen::Matrix<double, QuadrotorSlungLoadPlant::kNumParameters, 1> ToVector(
    const SlungLoadParameters& p) {
  Eigen::Matrix<double, QuadrotorSlungLoadPlant::kNumParameters, 1> v;
  v << p.quadrotor_mass, p.payload_mass, p.cable_length, p.gravity, p.inertia_diagonal,
      p.cable_restitution;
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
  return p;
}

VectorXd ValidatedInitialState(const std::optional<VectorXd>& initial_state) {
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
  return SlungLoadDynamics::Normalized(x);
}

}  // namespace

QuadrotorSlungLoadPlant::QuadrotorSlungLoadPlant(const SlungLoadParameters& parameters,
                                                 const std::optional<VectorXd>& initial_state,
                                                 std::string name)
    : LeafSystem(std::move(name)), default_parameters_(parameters) {
  default_parameters_.Validate();
  DeclareContinuousState(ValidatedInitialState(initial_state));
  DeclareNumericParameters(ToVector(default_parameters_));
  DeclareDiscreteState(Eigen::Vector3d::Zero());
  DeclareVectorInputPort("thrust", 1);
  DeclareVectorInputPort("torque", 3);
  DeclareVectorInputPort("force_quadrotor", 3);
  DeclareVectorInputPort("force_payload", 3);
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
  DeclareWitnessFunction("cable slackens", WitnessDirection::kPositiveThenNonPositive,
                         &QuadrotorSlungLoadPlant::SlackeningGuard,
                         &QuadrotorSlungLoadPlant::Slacken);
  DeclareWitnessFunction("cable tightens", WitnessDirection::kPositiveThenNonPositive,
                         &QuadrotorSlungLoadPlant::TighteningGuard,
                         &QuadrotorSlungLoadPlant::Tighten);
}

QuadrotorSlungLoadPlant::CableMode QuadrotorSlungLoadPlant::mode(const Context& context) const {
  ValidateContext(context);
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

double QuadrotorSlungLoadPlant::SlackeningGuard(const Context& context) const {
  if (IsSlack(context)) return 1.0;
  const VectorXd& p = context.get_numeric_parameters();
  return tension_output().Eval(context)[0] / (p[kPayloadMass] * p[kGravity]);
}

double QuadrotorSlungLoadPlant::TighteningGuard(const Context& context) const {
  if (!IsSlack(context)) return 1.0;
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
  const double restitution = (e * v_r < kCaptureSpeed) ? 0.0 : e;
  const HybridCable::Impact impact = HybridCable::ApplyImpact(p, restitution, &x);
  Eigen::VectorXd& xd = context->get_mutable_discrete_state();
  xd[kImpacts] += 1.0;
  xd[kDissipatedEnergy] += impact.dissipated_energy;
  if (restitution > 0.0) {
    context->SetContinuousState(x);
    return;
  }
  // The cable is taut afterwards only if it then pulls; else the bodies drift back together.
  context->SetContinuousState(HybridCable::ToTaut(x));
  xd[kMode] = static_cast<double>(CableMode::kTaut);
  if (tension_output().Eval(*context)[0] < 0.0) {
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

void QuadrotorSlungLoadPlant::Evaluate(const Context& context, SlungLoadEvaluation* result) const {
  const SlungLoadParameters p = FromVector(context.get_numeric_parameters());
  const StateVector x = context.get_continuous_state();
  SlungLoadInput u;
  u.thrust = thrust_input().Eval(context)[0];
  u.torque = torque_input().Eval(context);
  u.force_quadrotor = force_quadrotor_input().Eval(context);
  u.force_payload = force_payload_input().Eval(context);
  if (IsSlack(context)) {
    HybridCable::EvaluateSlack(p, x, u, result);
  } else {
    SlungLoadDynamics::Evaluate(p, x, u, result);
  }
}

void QuadrotorSlungLoadPlant::DoCalcTimeDerivatives(const Context& context,
                                                    Eigen::Ref<VectorXd> derivatives) const {
  SlungLoadEvaluation result;
  Evaluate(context, &result);
  derivatives = result.derivative;
}

std::string QuadrotorSlungLoadPlant::DoCheckInvariants(const Context& context) const {
  const auto x = context.get_continuous_state();
  if (!x.allFinite()) {
    std::ostringstream message;
    message << "plant '" << name() << "' state is not finite: [" << x.transpose() << "]";
    return message.str();
  }
  if (IsSlack(context)) {
    const double excess = x.segment<3>(SlungLoadState::kCableDirection).norm() - 1.0;
    if (excess > 1e-6) {
      std::ostringstream message;
      message << "plant '" << name() << "': the slack payload is beyond the cable's length ("
              << excess << " L too far): a missed \"cable tightens\" event";
      return message.str();
    }
    return {};
  }
  // Through the (cached) output port, so a logger reading the tension shares the work.
  const double tension = tension_output().Eval(context)[0];
  const double mp = context.get_numeric_parameters()[kPayloadMass];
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
  *value = IsSlack(context) ? HybridCable::DirectionView(x) : SlungLoadDynamics::Normalized(x);
}

void QuadrotorSlungLoadPlant::CalcSwing(const Context& context, VectorXd* value) const {
  if (IsSlack(context)) {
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
  const StateVector x = IsSlack(context) ? raw : SlungLoadDynamics::Normalized(raw);
  const double length = context.get_numeric_parameters()[kCableLength];
  value->head<3>() = x.segment<3>(SlungLoadState::kPosition) +
                     length * x.segment<3>(SlungLoadState::kCableDirection);
  value->tail<3>() =
      x.segment<3>(SlungLoadState::kVelocity) + length * x.segment<3>(SlungLoadState::kCableRate);
}

void QuadrotorSlungLoadPlant::CalcAcceleration(const Context& context, VectorXd* value) const {
  SlungLoadEvaluation result;
  Evaluate(context, &result);
  *value = result.quadrotor_acceleration;
}

void QuadrotorSlungLoadPlant::CalcMode(const Context& context, VectorXd* value) const {
  (*value)[0] = context.get_discrete_state()[kMode];
}

void QuadrotorSlungLoadPlant::CalcTension(const Context& context, VectorXd* value) const {
  SlungLoadEvaluation result;
  Evaluate(context, &result);
  (*value)[0] = result.tension;
}

}  // namespace slung
