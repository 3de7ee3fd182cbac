// The paper's 20-s helix flight with a 1 kg payload (no file output): the closed-loop diagram
// (plant, trajectory, position controller, mass estimator, attitude controller, drag) against
// the same dynamics and control fused into one hand-written right-hand side, both integrated by
// the same CVODE settings. Reports wall time per flight, steps, RHS evaluations and the
// real-time factor (simulated seconds per wall second).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>

#include "closed_loop/closed_loop.h"
#include "config/scenario.h"
#include "slung_source_paths.h"
#include "systems/controllers/geometric_attitude_controller.h"
#include "systems/controllers/parameter_adaptive_control_law.h"
#include "systems/disturbances/drag_disturbance.h"
#include "systems/plant/slung_load_dynamics.h"
#include "systems/simulation/simulation_error.h"
#include "systems/simulation/simulator.h"
#include "systems/trajectories/helix_trajectory.h"

namespace slung {
namespace {

Scenario HelixScenario() {
  return LoadScenario(std::string(SLUNG_SOURCE_DIR) + "/examples/scenarios/paper-helix-1kg.yaml");
}

// Plant (19 states) + mass estimate (1 state), every block's equations in one function, with
// the diagram plant's safety work done once per point: the cable tension checked at every
// accepted step and watched by CVODE's root finding (the plant's "cable slackens" witness).
// Derivatives and tension come from one cache entry, so the RHS, the guard and the check at the
// same point share one evaluation, as the diagram's cached outputs do.
class FusedHelixFlight final : public LeafSystem {
 public:
  explicit FusedHelixFlight(const Scenario& s)
      : LeafSystem("fused"),
        parameters_(s.vehicle),
        law_(Model(s), *s.gain_schedule),
        schedule_(s.gain_schedule),
        helix_(s.trajectory.helix),
        attitude_(AttitudeGains::FromBandwidth(
            s.vehicle.inertia_diagonal, s.attitude_natural_frequency, s.attitude_damping_ratio)),
        max_estimate_(s.max_mass_estimate) {
    drag_.linear = s.drag_mu1;
    drag_.quadratic = s.drag_mu2;
    Eigen::VectorXd x0(SlungLoadState::kSize + 1);
    x0 << InitialPlantState(s), s.initial_mass_estimate;
    DeclareContinuousState(x0);
    evaluation_ = &DeclareCacheEntry("evaluation", kSize + 1, &FusedHelixFlight::CalcEvaluation);
    DeclareWitnessFunction("cable slackens", WitnessDirection::kPositiveThenNonPositive,
                           &FusedHelixFlight::SlackeningGuard, &FusedHelixFlight::Slacken);
  }

 private:
  static constexpr int kSize = SlungLoadState::kSize + 1;  // derivatives, then the tension

  static ControllerModel Model(const Scenario& s) {
    ControllerModel m;
    m.quadrotor_mass = s.vehicle.quadrotor_mass;
    m.cable_length = s.vehicle.cable_length;
    m.gravity = s.vehicle.gravity;
    m.heading = s.heading;
    return m;
  }

  double Tension(const Context& c) const { return evaluation_->Eval(c)[kSize]; }

  std::string DoCheckInvariants(const Context& c) const override {
    return Tension(c) < 0.0 ? "cable tension negative" : "";
  }

  // The plant's guard: tension over the payload's weight, plus the same slack tolerance.
  double SlackeningGuard(const Context& c) const {
    return Tension(c) / (parameters_.payload_mass * parameters_.gravity) + 1e-9;
  }

  void Slacken(Context* c) const {
    throw SimulationError(c->get_time(), "the hand-written flight models a taut cable only");
  }

  void DoCalcTimeDerivatives(const Context& c, Eigen::Ref<Eigen::VectorXd> d) const override {
    d = evaluation_->Eval(c).head<kSize>();
  }

  void CalcEvaluation(const Context& c, Eigen::VectorXd* value) const {
    const auto x = c.get_continuous_state();
    const SlungLoadDynamics::StateVector plant = x.head<SlungLoadState::kSize>();
    const double m_hat = std::clamp(x[SlungLoadState::kSize], 0.0, max_estimate_);
    const ReferenceSample reference = helix_.Evaluate(c.get_time());
    PositionControlOutput control;
    law_.Compute(plant, reference, m_hat, &control);
    const Eigen::Vector4d q = plant.segment<4>(SlungLoadState::kQuaternion).normalized();
    const Eigen::Matrix3d r = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
    SlungLoadInput u;
    u.thrust = control.thrust;
    u.torque = GeometricAttitudeController::ComputeTorque(
        attitude_, parameters_.inertia_diagonal, r,
        plant.segment<3>(SlungLoadState::kAngularVelocity), control.desired_attitude,
        Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    u.force_quadrotor = DragDisturbance::Force(drag_, plant.segment<3>(SlungLoadState::kVelocity));
    SlungLoadEvaluation e;
    SlungLoadDynamics::Evaluate(parameters_, plant, u, &e);
    value->head<SlungLoadState::kSize>() = e.derivative;
    const double raw = x[SlungLoadState::kSize];
    double rate = schedule_->Evaluate(m_hat).km * control.u_q[2];
    if ((raw <= 0.0 && rate < 0.0) || (raw >= max_estimate_ && rate > 0.0)) rate = 0.0;
    (*value)[SlungLoadState::kSize] = rate;
    (*value)[kSize] = e.tension;
  }

  SlungLoadParameters parameters_;
  ParameterAdaptiveControlLaw law_;
  std::shared_ptr<const GainSchedule> schedule_;
  HelixTrajectory helix_;
  AttitudeGains attitude_;
  DragParameters drag_;
  double max_estimate_;
  const CacheEntry* evaluation_ = nullptr;
};

void Fly(const System& system, const SimulatorConfig& config, double duration,
         benchmark::State& state) {
  IntegratorStatistics stats;
  double wall = 0.0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    Simulator sim(system, nullptr, config);
    sim.AdvanceTo(duration);
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    stats = sim.statistics();
    benchmark::DoNotOptimize(sim.get_context().get_continuous_state()[0]);
  }
  state.counters["steps"] = static_cast<double>(stats.steps);
  state.counters["rhs_evals"] = static_cast<double>(stats.rhs_evaluations);
  state.counters["realtime_factor"] = duration * state.iterations() / wall;
}

void BM_HelixFlightDiagram(benchmark::State& state) {
  const Scenario s = HelixScenario();
  const ClosedLoop loop = BuildClosedLoop(s, /*log=*/false);
  Fly(*loop.diagram, s.integrator, s.duration, state);
}

void BM_HelixFlightHandWritten(benchmark::State& state) {
  const Scenario s = HelixScenario();
  const FusedHelixFlight fused(s);
  Fly(fused, s.integrator, s.duration, state);
}

BENCHMARK(BM_HelixFlightDiagram)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HelixFlightHandWritten)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace slung
