#include "closed_loop/tracking_flight.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "closed_loop/closed_loop.h"
#include "systems/math/so3.h"
#include "systems/plant/slung_load_state.h"
#include "systems/simulation/simulator.h"

namespace slung {

TrackingFlight RunTrackingFlight(const Scenario& scenario) {
  if (!scenario.payload_changes.empty()) {
    throw std::invalid_argument("RunTrackingFlight: payload changes are not supported");
  }
  const auto start = std::chrono::steady_clock::now();
  TrackingFlight flight;
  ClosedLoop loop = BuildClosedLoop(scenario, /*log=*/true);
  Simulator simulator(*loop.diagram, nullptr, scenario.integrator);
  const LeafSystem& controller = *loop.position_controller;
  const OutputPort& attitude_port = controller.GetOutputPort("desired_attitude");
  const InputPort& reference_port = controller.GetInputPort("reference");
  flight.tracking = TimeSeries(4, {"attitude_error", "x_c", "y_c", "z_c"});
  const double period = scenario.log_period;
  const long samples = static_cast<long>(std::floor(scenario.duration / period + 1e-9)) + 1;
  flight.tracking.Reserve(static_cast<int>(samples));
  Eigen::VectorXd row(4);
  for (long k = 0; k < samples; ++k) {
    if (k == 0) {
      simulator.Initialize();
    } else {
      simulator.AdvanceTo(static_cast<double>(k) * period);
    }
    const Context& root = simulator.get_context();
    const Context& c = loop.diagram->GetSubsystemContext(controller, root);
    const Eigen::VectorXd& rd = attitude_port.Eval(c);
    const Eigen::VectorXd& reference = reference_port.Eval(c);
    const Context& pc = loop.diagram->GetSubsystemContext(*loop.plant, root);
    const Eigen::VectorXd& x = loop.plant->state_output().Eval(pc);
    const Eigen::Matrix3d r = QuaternionToRotation(x.segment<4>(SlungLoadState::kQuaternion));
    const Eigen::Matrix3d r_d = Eigen::Map<const Eigen::Matrix3d>(rd.data());
    row[0] = RotationAngle(r.transpose() * r_d);
    row.tail<3>() = reference.head<3>();
    flight.tracking.Append(root.get_time(), row);
  }
  if (simulator.get_context().get_time() < scenario.duration) {
    simulator.AdvanceTo(scenario.duration);
  }
  flight.result = CollectFlightResult(loop, simulator, start);
  return flight;
}

}  // namespace slung
