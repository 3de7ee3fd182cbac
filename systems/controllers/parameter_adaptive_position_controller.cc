#include "systems/controllers/parameter_adaptive_position_controller.h"

namespace slung {

ParameterAdaptivePositionController::ParameterAdaptivePositionController(
    const ControllerModel& model, const GainSchedule& schedule, std::string name)
    : LeafSystem(std::move(name)), law_(model, schedule) {
  state_port_ = DeclareVectorInputPort("state", SlungLoadState::kSize).index();
  reference_port_ = DeclareVectorInputPort("reference", Trajectory::kSize).index();
  mass_port_ = DeclareVectorInputPort("mass_estimate", 1).index();
  using Self = ParameterAdaptivePositionController;
  DeclareVectorOutputPort("thrust", 1, &Self::CalcThrust, DirectFeedthrough::kYes);
  DeclareVectorOutputPort("desired_attitude", 9, &Self::CalcAttitude, DirectFeedthrough::kYes);
  DeclareVectorOutputPort("u_q", 3, &Self::CalcUq, DirectFeedthrough::kYes);
  DeclareVectorOutputPort("force", 3, &Self::CalcForce, DirectFeedthrough::kYes);
  DeclareVectorOutputPort("u_l", 2, &Self::CalcUl, DirectFeedthrough::kYes);
  // One evaluation of the law serves every output through the port cache.
  packed_port_ =
      DeclareVectorOutputPort("packed", kPackedSize, &Self::CalcPacked, DirectFeedthrough::kYes)
          .index();
}

void ParameterAdaptivePositionController::CalcPacked(const Context& context,
                                                     Eigen::VectorXd* packed) const {
  const ParameterAdaptiveControlLaw::StateVector x = get_input_port(state_port_).Eval(context);
  const Eigen::VectorXd& r = get_input_port(reference_port_).Eval(context);
  ReferenceSample ref;
  ref.position = r.segment<3>(Trajectory::kPosition);
  ref.velocity = r.segment<3>(Trajectory::kVelocity);
  ref.acceleration = r.segment<3>(Trajectory::kAcceleration);
  const double m_hat = get_input_port(mass_port_).Eval(context)(0);
  PositionControlOutput out;
  law_.Compute(x, ref, m_hat, &out);
  (*packed)(kThrust) = out.thrust;
  packed->segment<9>(kAttitude) =
      Eigen::Map<const Eigen::Matrix<double, 9, 1>>(out.desired_attitude.data());
  packed->segment<3>(kUq) = out.u_q;
  packed->segment<3>(kForce) = out.force;
  packed->segment<2>(kUl) = out.u_l;
}

const Eigen::VectorXd& ParameterAdaptivePositionController::Packed(const Context& context) const {
  return get_output_port(packed_port_).Eval(context);
}

void ParameterAdaptivePositionController::CalcThrust(const Context& c, Eigen::VectorXd* o) const {
  (*o)(0) = Packed(c)(kThrust);
}
void ParameterAdaptivePositionController::CalcAttitude(const Context& c, Eigen::VectorXd* o) const {
  *o = Packed(c).segment<9>(kAttitude);
}
void ParameterAdaptivePositionController::CalcUq(const Context& c, Eigen::VectorXd* o) const {
  *o = Packed(c).segment<3>(kUq);
}
void ParameterAdaptivePositionController::CalcForce(const Context& c, Eigen::VectorXd* o) const {
  *o = Packed(c).segment<3>(kForce);
}
void ParameterAdaptivePositionController::CalcUl(const Context& c, Eigen::VectorXd* o) const {
  *o = Packed(c).segment<2>(kUl);
}

}  // namespace slung
