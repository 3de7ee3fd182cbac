#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "campaigns/sweep_campaign.h"

namespace slung {

/// Sample statistics of one metric over the flights that flew (status ok or threshold).
/// Percentiles interpolate linearly between order statistics (Hyndman-Fan type 7: p-quantile
/// at rank (n − 1)p). Computed over the finite values; `non_finite` counts the others
/// (e.g. settling_time = inf for a flight that never settled). Undefined entries are NaN.
struct SampleStatistics {
  int count = 0;       ///< finite values
  int non_finite = 0;  ///< NaN or ±inf values
  double mean = 0, std = 0, min = 0, p5 = 0, p25 = 0, p50 = 0, p75 = 0, p95 = 0, max = 0;
};
SampleStatistics ComputeSampleStatistics(std::vector<double> values);
/// The p-quantile (type 7) of sorted finite values; NaN if empty.
double Percentile(const std::vector<double>& sorted, double p);

/// flights.csv: header "index,seed,status,<parameter keys>,<metrics>,reason", one row per
/// flight sorted by index, numbers printed with "%.10g" (C locale), the reason quoted.
std::string FormatSweepCsv(const SweepCampaign& campaign, const std::vector<SweepFlight>& flights);

/// summary.json: the campaign (file names, hash, mode, seed, parameters), counts per status,
/// failure rate = (failed + threshold) / (flights − invalid), SampleStatistics per metric and,
/// for parameters with at most 50 distinct values, the mean of each metric per value, and the
/// first 20 flights that are not ok with their reasons. Nothing in it depends on wall time,
/// threads or ranks.
nlohmann::json MakeSweepSummary(const SweepCampaign& campaign,
                                const std::vector<SweepFlight>& flights);
/// summary.md: the same as tables.
std::string FormatSweepSummaryMarkdown(const nlohmann::json& summary);

struct SweepOutputFiles {
  std::string csv, summary_json, summary_md;
  std::vector<std::string> plots;
  bool plots_skipped = false;
  std::string plots_note;  ///< why, when skipped
};

/// Writes DIR/flights.csv, DIR/summary.json, DIR/summary.md and (with `plots`, if gnuplot is
/// available and at least two flights flew) DIR/plots/histograms.png and one
/// DIR/plots/vs_<key>.png per numeric parameter (mean and 5-95 % band of every metric in bins
/// of the parameter), every file atomically. `flights` must hold each index exactly once.
SweepOutputFiles WriteSweepOutputs(const SweepCampaign& campaign, std::vector<SweepFlight> flights,
                                   const std::string& directory, bool plots);

}  // namespace slung
