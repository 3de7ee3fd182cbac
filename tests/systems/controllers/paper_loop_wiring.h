// The connections every hand-wired paper loop in these tests shares.
#pragma once

#include "systems/controllers/geometric_attitude_controller.h"
#include "systems/controllers/parameter_adaptive_position_controller.h"
#include "systems/estimators/mass_estimator.h"
#include "systems/framework/diagram_builder.h"
#include "systems/plant/quadrotor_slung_load_plant.h"
#include "systems/trajectories/trajectory.h"

namespace slung {
namespace test {

/// Wires plant → attitude and position controllers, trajectory → position controller,
/// position controller ⇄ mass estimator (eq. 69) and both controllers → plant. The forces on
/// the plant are left to the caller.
inline void ConnectPaperLoop(DiagramBuilder* b, const QuadrotorSlungLoadPlant& plant,
                             const GeometricAttitudeController& att,
                             const ParameterAdaptivePositionController& pos,
                             const MassEstimator& est, const Trajectory& traj) {
  b->Connect(plant.GetOutputPort("state"), att.GetInputPort("state"));
  b->Connect(plant.GetOutputPort("state"), pos.GetInputPort("state"));
  b->Connect(traj.GetOutputPort("reference"), pos.GetInputPort("reference"));
  b->Connect(est.GetOutputPort("mass_estimate"), pos.GetInputPort("mass_estimate"));
  b->Connect(pos.GetOutputPort("u_q"), est.GetInputPort("u_q"));
  b->Connect(pos.GetOutputPort("desired_attitude"), att.GetInputPort("desired_attitude"));
  b->Connect(pos.GetOutputPort("thrust"), plant.GetInputPort("thrust"));
  b->Connect(att.GetOutputPort("torque"), plant.GetInputPort("torque"));
}

}  // namespace test
}  // namespace slung
