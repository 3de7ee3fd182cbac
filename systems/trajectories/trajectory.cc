#include "systems/trajectories/trajectory.h"

namespace slung {

Trajectory::Trajectory(std::string name) : LeafSystem(std::move(name)) {
  DeclareVectorOutputPort("reference", kSize, &Trajectory::CalcReference, DirectFeedthrough::kNo);
}

void Trajectory::CalcReference(const Context& context, Eigen::VectorXd* reference) const {
  const ReferenceSample s = Evaluate(context.get_time());
  reference->segment<3>(kPosition) = s.position;
  reference->segment<3>(kVelocity) = s.velocity;
  reference->segment<3>(kAcceleration) = s.acceleration;
}

}  // namespace slung
