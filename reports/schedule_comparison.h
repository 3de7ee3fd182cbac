#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "reports/report_builder.h"
#include "reports/reproduction.h"
#include "stability/stability_certificate.h"
#include "systems/controllers/gain_schedule.h"

namespace slung {

/// Settings of CompareSchedules.
struct ScheduleComparisonOptions {
  double mass_min = 0.0;    ///< kg: the certificate and plot grid over payload mass
  double mass_max = 1.5;    ///< kg
  double mass_step = 0.01;  ///< kg
  /// σ of the pass criterion (as `slung verify --margin`): every Routh–Hurwitz condition > 0 and
  /// max Re λ(A2) ≤ −σ, 1/s.
  double margin = 0.0;
  int jobs = 0;  ///< designed-schedule flights in parallel; 0: hardware concurrency
};

/// A schedule's certificate of A2 (eq. 70) over the mass grid, and what it says.
struct ScheduleStability {
  StabilityCertificate certificate;
  double max_abscissa = 0.0;          ///< max over the grid of max Re λ(A2), 1/s
  double worst_mass = 0.0;            ///< kg, where max_abscissa is reached
  std::vector<double> failed_masses;  ///< kg, in grid order
  /// max Re λ over the masses that pass (NaN if none does), 1/s: the margin is its negative.
  double max_abscissa_where_passing = 0.0;
};

/// The var-param controller on one paper case with both schedules: IAE per channel (x, y, z in
/// m s; α, β in rad s) from ComputeRunMetrics, and the peak of the logged thrust, N.
struct ScheduleCaseIae {
  std::string name;   ///< PaperCase::name
  std::string title;  ///< PaperCase::title
  double payload_mass = 0.0;
  Eigen::Matrix<double, 5, 1> reference_iae = Eigen::Matrix<double, 5, 1>::Zero();
  Eigen::Matrix<double, 5, 1> designed_iae = Eigen::Matrix<double, 5, 1>::Zero();
  double reference_max_thrust = 0.0;
  double designed_max_thrust = 0.0;
  bool designed_failed = false;  ///< the designed flight raised SimulationError
  std::string designed_failure;
};

/// A designed schedule against the reference one (the schedule the reproduction's var-param
/// flights used: Table 2 in `slung reproduce`).
struct ScheduleComparison {
  std::string designed_name;  ///< e.g. the schedule file as given
  std::shared_ptr<const GainSchedule> reference;
  std::shared_ptr<const GainSchedule> designed;
  double cable_length = 0.0;  ///< m, of the flown scenarios
  double gravity = 0.0;       ///< m/s²
  ScheduleComparisonOptions options;
  std::vector<double> masses;  ///< the grid, kg
  ScheduleStability reference_stability;
  ScheduleStability designed_stability;
  std::vector<ScheduleCaseIae> cases;
  /// Σ over cases and the five channels of the IAE (NaN if a designed flight failed).
  double reference_total_iae = 0.0;
  double designed_total_iae = 0.0;
  double iae_reduction = 0.0;  ///< 1 − designed/reference (0.455 is 45.5 % lower)
};

/// Certifies both schedules over the grid and flies `designed` on the cases of `flown` (the
/// var-param scenario of each, with only the gain schedule changed), in parallel; the Table 2
/// side reuses the flights of `flown`. Deterministic whatever options.jobs. Throws
/// std::invalid_argument for no cases or a bad grid.
ScheduleComparison CompareSchedules(const std::vector<ReproductionCase>& flown,
                                    std::shared_ptr<const GainSchedule> designed,
                                    const std::string& designed_name,
                                    const ScheduleComparisonOptions& options = {});

/// The report section of a comparison: result, IAE table, margins per mass, and (when
/// `figures`) the PNGs figures/design-gains.png, design-poles.png, design-abscissa.png written
/// under `report_directory` with gnuplot (if gnuplot is missing or fails, the section says so).
ReportSection ScheduleComparisonSection(const ScheduleComparison& comparison,
                                        const std::string& report_directory, bool figures);

/// The section when no designed schedule is compared, stating `reason`.
ReportSection SkippedScheduleComparisonSection(const std::string& reason);

/// Title of the sections above.
inline constexpr const char* kScheduleComparisonTitle = "Designed gain schedule against Table 2";

}  // namespace slung
