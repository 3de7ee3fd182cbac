#include "campaigns/sweep_campaign.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <limits>
#include <new>
#include <optional>

#include "analysis/metrics.h"
#include "closed_loop/scenario_runner.h"
#include "common/parallel_for.h"
#include "common/string_format.h"
#include "config/config_error.h"

namespace slung {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;

double Metric(const std::string& name, const RunMetrics& m, const FlightResult& result) {
  if (name == "position_iae") return m.position_iae;
  if (name == "iae_x") return m.x.iae;
  if (name == "iae_y") return m.y.iae;
  if (name == "iae_z") return m.z.iae;
  if (name == "iae_alpha") return m.alpha.iae;
  if (name == "iae_beta") return m.beta.iae;
  if (name == "final_position_error") {
    return std::sqrt(m.x.final_error * m.x.final_error + m.y.final_error * m.y.final_error +
                     m.z.final_error * m.z.final_error);
  }
  if (name == "steady_state_position_error") return m.steady_state_position_error;
  if (name == "settling_time") {
    return m.settled ? m.settling_time : std::numeric_limits<double>::infinity();
  }
  if (name == "overshoot_percent") return m.overshoot_percent;
  if (name == "peak_swing") return m.peak_swing;
  if (name == "residual_swing") return m.residual_swing;
  if (name == "thrust_effort") return m.thrust_effort;
  if (name == "final_mass_estimate") return m.final_mass_estimate;
  if (name == "relative_mass_error") return m.relative_mass_error;
  if (name == "solver_steps") return static_cast<double>(result.statistics.steps);
  // The cable's events (summary.json's "cable"): the snatch load and the time slack.
  if (name == "peak_tension") return result.cable.at("peak_tension").get<double>();
  if (name == "slack_time") return result.cable.at("slack_time").get<double>();
  if (name == "slack_intervals") return result.cable.at("slack_intervals").get<double>();
  if (name == "impact_energy") return result.cable.at("impact_energy").get<double>();
  throw std::logic_error("SweepCampaign: unknown metric " + name);
}

std::string OneLine(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  std::replace(s.begin(), s.end(), '\r', ' ');
  return s;
}

}  // namespace

bool SweepFlight::operator==(const SweepFlight& other) const {
  if (index != other.index || seed != other.seed || status != other.status ||
      reason != other.reason || metrics.size() != other.metrics.size()) {
    return false;
  }
  for (size_t k = 0; k < metrics.size(); ++k) {
    const bool both_nan = std::isnan(metrics[k]) && std::isnan(other.metrics[k]);
    if (!both_nan && metrics[k] != other.metrics[k]) return false;
  }
  return true;
}

SweepCampaign::SweepCampaign(SweepConfig config)
    : config_(std::move(config)),
      overlay_(config_.scenario_text, config_.scenario_path, config_.overrides,
               config_.source + " (overrides)") {
  // The scenario with the overrides alone, then each swept key with its representative values.
  try {
    overlay_.Parse({}, SweepFlightSeed(config_.seed, 0), config_.source,
                   config_.scenario_path + " with the overrides of " + config_.source);
  } catch (const ConfigError& e) {
    throw ConfigError(config_.source + ": key 'scenario' (with the overrides): " + e.what());
  }
  for (size_t j = 0; j < config_.parameters.size(); ++j) {
    const SweepParameter& p = config_.parameters[j];
    std::vector<SweepValue> representatives = p.values;
    switch (p.distribution) {
      case SweepParameter::Distribution::kUniform:
      case SweepParameter::Distribution::kLogUniform:
        representatives = {SweepValue::Number(p.a), SweepValue::Number(p.b)};
        break;
      case SweepParameter::Distribution::kNormal:
        representatives = {SweepValue::Number(p.a)};
        break;
      default:
        break;
    }
    for (const SweepValue& v : representatives) {
      const std::string where = "parameters[" + std::to_string(j) + "].key";
      try {
        overlay_.Parse({{p.key, v.ToYaml(p.broadcast)}}, SweepFlightSeed(config_.seed, 0),
                       config_.source, config_.scenario_path);
      } catch (const ConfigError& e) {
        throw ConfigError(config_.source + ": key '" + where + "' (" + p.key + " = " +
                          v.ToString() + "): the scenario rejects it: " + e.what());
      }
    }
  }
}

std::vector<SweepValue> SweepCampaign::ParameterValues(int flight) const {
  if (flight < 0 || flight >= config_.flights) {
    throw std::out_of_range("SweepCampaign: flight " + std::to_string(flight) + " outside [0, " +
                            std::to_string(config_.flights) + ")");
  }
  const int n = static_cast<int>(config_.parameters.size());
  std::vector<SweepValue> values(n);
  if (config_.mode == SweepConfig::Mode::kGrid) {
    int point = flight / config_.repeats;
    for (int j = n - 1; j >= 0; --j) {  // the last parameter varies fastest
      const int size = static_cast<int>(config_.parameters[j].values.size());
      values[j] = config_.parameters[j].values[point % size];
      point /= size;
    }
    return values;
  }
  for (int j = 0; j < n; ++j) {
    const SweepParameter& p = config_.parameters[j];
    const double u = SweepUniform(config_.seed, flight, j, 0);
    switch (p.distribution) {
      case SweepParameter::Distribution::kUniform:
        values[j] = SweepValue::Number(p.a + (p.b - p.a) * u);
        break;
      case SweepParameter::Distribution::kLogUniform:
        values[j] =
            SweepValue::Number(std::exp(std::log(p.a) + (std::log(p.b) - std::log(p.a)) * u));
        break;
      case SweepParameter::Distribution::kNormal: {
        // Box-Muller on two independent draws; u in (0, 1) so the log is finite.
        const double u2 = SweepUniform(config_.seed, flight, j, 1);
        values[j] =
            SweepValue::Number(p.a + p.b * std::sqrt(-2.0 * std::log(u)) * std::cos(2 * kPi * u2));
        break;
      }
      case SweepParameter::Distribution::kChoice:
      case SweepParameter::Distribution::kGrid: {
        const size_t size = p.values.size();
        values[j] =
            p.values[std::min(size - 1, static_cast<size_t>(u * static_cast<double>(size)))];
        break;
      }
    }
  }
  return values;
}

ScenarioOverlay::Values SweepCampaign::FlightValues(int flight) const {
  const std::vector<SweepValue> values = ParameterValues(flight);
  ScenarioOverlay::Values texts;
  for (size_t j = 0; j < values.size(); ++j) {
    texts.emplace_back(config_.parameters[j].key,
                       values[j].ToYaml(config_.parameters[j].broadcast));
  }
  return texts;
}

std::string SweepCampaign::ScenarioText(int flight) const {
  return overlay_.Text(FlightValues(flight), SweepFlightSeed(config_.seed, flight), config_.source);
}

std::string SweepCampaign::FlightSource(int flight) const {
  return config_.scenario_path + " (flight " + std::to_string(flight) + " of " + config_.source +
         ")";
}

Scenario SweepCampaign::FlightScenario(int flight) const {
  return overlay_.Parse(FlightValues(flight), SweepFlightSeed(config_.seed, flight), config_.source,
                        FlightSource(flight));
}

SweepFlight SweepCampaign::Fly(int flight) const {
  SweepFlight row;
  row.index = flight;
  row.seed = SweepFlightSeed(config_.seed, flight);
  row.metrics.assign(config_.metrics.size(), kNaN);
  Scenario scenario;
  try {
    scenario = FlightScenario(flight);
  } catch (const ConfigError& e) {
    row.status = "invalid";
    row.reason = OneLine(e.what());
    return row;
  }
  try {
    const FlightResult result = RunScenario(scenario, FlightLog::kMetrics);
    MetricsOptions options;
    options.payload_mass = scenario.final_payload_mass();
    const RunMetrics m = ComputeRunMetrics(result.log, options);
    for (size_t k = 0; k < config_.metrics.size(); ++k) {
      row.metrics[k] = Metric(config_.metrics[k], m, result);
    }
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    row.status = "failed";
    row.reason = OneLine(e.what());
    return row;
  }
  row.status = "ok";
  for (const auto& [name, limit] : config_.failure_limits) {
    const size_t k = static_cast<size_t>(
        std::find(config_.metrics.begin(), config_.metrics.end(), name) - config_.metrics.begin());
    const double v = row.metrics[k];
    if (!(v <= limit)) {  // NaN fails too: an undefined metric cannot show success
      row.status = "threshold";
      row.reason += (row.reason.empty() ? "" : "; ") +
                    StrFormat("%s = %.6g exceeds the failure limit %.6g", name.c_str(), v, limit);
    }
  }
  return row;
}

std::vector<SweepFlight> FlySweepFlights(const SweepCampaign& campaign,
                                         const std::vector<int>& indices, int jobs,
                                         const std::function<void(const SweepFlight&)>& done,
                                         const std::function<bool()>& stop) {
  std::vector<std::optional<SweepFlight>> slots(indices.size());
  ParallelForOptions options;
  options.jobs = jobs;
  options.stop_on_error = true;
  options.cancel = stop;
  if (done) options.progress = [&](int i) { done(*slots[i]); };
  ParallelFor(static_cast<int>(indices.size()), options,
              [&](int i) { slots[i] = campaign.Fly(indices[i]); });
  std::vector<SweepFlight> flights;
  for (std::optional<SweepFlight>& s : slots) {
    if (s) flights.push_back(std::move(*s));
  }
  return flights;
}

}  // namespace slung
