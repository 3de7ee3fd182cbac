#pragma once

#include <memory>
#include <string>
#include <vector>

#include "config/scenario.h"
#include "design/design_constraints.h"  // NominalFullLoop
#include "reports/report_builder.h"
#include "reports/reproduction.h"
#include "stability/continuum_certificate.h"
#include "stability/disk_margin.h"
#include "stability/full_loop_matrix.h"
#include "stability/parameter_lyapunov.h"
#include "stability/stability_certificate.h"
#include "systems/controllers/gain_schedule.h"

namespace slung {

/// Settings of ComputeGuarantees (the intervals and grids of `slung verify`'s options).
struct GuaranteesOptions {
  double mass_min = 0.0;    ///< kg: the payload range the schedules are meant for
  double mass_max = 1.5;    ///< kg
  double inner_min = 0.05;  ///< kg: the range [inner_min, mass_max] avoids Table 2's 0 kg
  double grid_step = 0.05;  ///< kg: grid of the certificate, model uncertainty, disk margins
  double margin = 0.0;      ///< σ ≥ 0 of every certificate, 1/s
};

/// What is proven for one schedule (docs/stability.md §8, §11–14).
struct ScheduleGuarantees {
  std::string name;  ///< "Table 2", or the designed schedule's file
  std::shared_ptr<const GainSchedule> schedule;
  StabilityCertificate grid;                ///< `verify --masses mass_min:mass_max:grid_step`
  ContinuumCertificate continuum;           ///< `--continuum mass_min:mass_max`
  ContinuumCertificate continuum_inner;     ///< `--continuum inner_min:mass_max`
  MovingEstimateCertificate moving;         ///< `--moving-estimate mass_min:mass_max`
  MovingEstimateCertificate moving_inner;   ///< `--moving-estimate inner_min:mass_max`
  std::vector<UncertaintyRow> uncertainty;  ///< `--model-uncertainty` on the grid from inner_min
  std::vector<DiskMarginRow> disk_margins;  ///< `--disk-margins` on the grid from inner_min
};

/// The largest |dm̂/dt| of one flown var-param flight, between log samples.
struct EstimateRate {
  std::string title;        ///< PaperCase::title
  double max_rate = 0.0;    ///< kg/s
  double at_time = 0.0;     ///< s, where it occurs (the later sample)
  double inner_time = 0.0;  ///< s, first sample with m̂ ≥ inner_min (NaN if never)
};

/// Everything the Guarantees section states.
struct Guarantees {
  GuaranteesOptions options;
  FullLoopParameters nominal;     ///< the flown vehicle and attitude loop
  double initial_estimate = 0.0;  ///< m̂(0) of the flights, kg
  std::vector<ScheduleGuarantees> schedules;
  std::vector<EstimateRate> rates;  ///< one per flown case
};

/// The guarantees of the schedule the var-param flights of `flown` used (Table 2 in `slung
/// reproduce`) and, when `designed` is not null, of `designed`; plus the estimate rates of
/// the flights. Deterministic. Throws std::invalid_argument for no cases, bad options or a
/// schedule type the continuum and moving-estimate certificates do not support.
Guarantees ComputeGuarantees(const std::vector<ReproductionCase>& flown,
                             std::shared_ptr<const GainSchedule> designed,
                             const std::string& designed_name,
                             const GuaranteesOptions& options = {});

/// A schedule and the name its column carries.
struct NamedSchedule {
  std::string name;
  std::shared_ptr<const GainSchedule> schedule;
};

/// The same with any number of designed schedules, one column each after Table 2's.
Guarantees ComputeGuarantees(const std::vector<ReproductionCase>& flown,
                             const std::vector<NamedSchedule>& designed,
                             const GuaranteesOptions& options = {});

/// The largest |dm̂/dt| of `log` (channels t, m_hat) and when m̂ first reaches `inner_min`.
EstimateRate MaxEstimateRate(const TimeSeries& log, double inner_min);

/// The report section: a table of which guarantee holds for which schedule, with its numbers,
/// how to read each row, what none of them covers, and (when `figures`) the PNG
/// figures/guarantees-margins.png (minimum attitude bandwidth and disk margins over mass)
/// written under `report_directory` (a gnuplot failure is noted in the text).
ReportSection GuaranteesSection(const Guarantees& guarantees, const std::string& report_directory,
                                bool figures);

/// Title of the section.
inline constexpr const char* kGuaranteesTitle = "Guarantees: what is proven for each schedule";

}  // namespace slung
