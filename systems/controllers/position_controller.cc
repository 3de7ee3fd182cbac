#include "systems/controllers/position_controller.h"

#include <stdexcept>

namespace slung {

PositionController::PositionController(std::unique_ptr<PositionControlLaw> law, LawSignal signal,
                                       std::string name)
    : LeafSystem(std::move(name)), law_(std::move(law)) {
  if (law_ == nullptr) throw std::invalid_argument("PositionController: null law");
  state_port_ = DeclareVectorInputPort("state", SlungLoadState::kSize).index();
  reference_port_ = DeclareVectorInputPort("reference", Trajectory::kSize).index();
  mass_port_ = DeclareVectorInputPort("mass_estimate", 1).index();
  if (law_->uses_disturbance_estimate()) {
    disturbance_port_ = DeclareVectorInputPort("disturbance_estimate", 3).index();
  }
  law_output_ =
      &DeclareCacheEntry("law output", kLawOutputSize, &PositionController::CalcLawOutput);
  DeclareSliceOutput("thrust", kThrust, 1);
  DeclareSliceOutput("desired_attitude", kAttitude, 9);
  DeclareSliceOutput("u_q", kUq, 3);
  DeclareSliceOutput("force", kForce, 3);
  switch (signal) {
    case LawSignal::kSwingCommand:
      DeclareSliceOutput("u_l", kUl, 2);
      break;
    case LawSignal::kSurface:
      DeclareSliceOutput("surface", kSurface, 3);
      break;
  }
}

void PositionController::DeclareSliceOutput(std::string name, int offset, int size) {
  const CacheEntry* entry = law_output_;
  DeclareVectorOutputPort(
      std::move(name), size,
      [entry, offset](const Context& context, Eigen::VectorXd* out) {
        *out = entry->Eval(context).segment(offset, out->size());
      },
      DirectFeedthrough::kYes);
}

void PositionController::CalcLawOutput(const Context& context, Eigen::VectorXd* packed) const {
  const PositionControlLaw::StateVector x = get_input_port(state_port_).Eval(context);
  const Eigen::VectorXd& r = get_input_port(reference_port_).Eval(context);
  ReferenceSample ref;
  ref.position = r.segment<3>(Trajectory::kPosition);
  ref.velocity = r.segment<3>(Trajectory::kVelocity);
  ref.acceleration = r.segment<3>(Trajectory::kAcceleration);
  const double m_hat = get_input_port(mass_port_).Eval(context)(0);
  PositionControlOutput out;
  if (disturbance_port_ >= 0) {
    const Eigen::Vector3d d_hat = get_input_port(disturbance_port_).Eval(context).head<3>();
    law_->ComputeWithDisturbance(x, ref, m_hat, d_hat, &out);
  } else {
    law_->Compute(x, ref, m_hat, &out);
  }
  (*packed)(kThrust) = out.thrust;
  packed->segment<9>(kAttitude) =
      Eigen::Map<const Eigen::Matrix<double, 9, 1>>(out.desired_attitude.data());
  packed->segment<3>(kUq) = out.u_q;
  packed->segment<3>(kForce) = out.force;
  packed->segment<2>(kUl) = out.u_l;
  packed->segment<3>(kSurface) = out.surface;
}

}  // namespace slung
