// `slung verify SCHEDULE.yaml [--masses a:b:step] [--margin σ] [--out FILE.json]`: the
// stability certificate of a gain schedule (stability/stability_certificate.h) over payload mass.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "apps/slung/cli_common.h"
#include "apps/slung/commands.h"
#include "apps/slung/verify_region.h"
#include "common/atomic_file.h"
#include "common/staged_output.h"
#include "common/string_format.h"
#include "common/version.h"
#include "config/config_error.h"
#include "config/gain_schedule_yaml.h"
#include "config/scenario.h"
#include "reports/guarantees_report.h"
#include "stability/continuum_certificate.h"
#include "stability/disk_margin.h"
#include "stability/full_loop_matrix.h"
#include "stability/parameter_lyapunov.h"
#include "stability/stability_certificate.h"

namespace slung::cli {
namespace {

// Prints the first failing condition of a continuum certificate to stderr; returns how many fail.
int ReportContinuumFailure(const std::optional<ContinuumCertificate>& continuum) {
  if (!continuum || continuum->pass) return 0;
  int failed = 0;
  for (const ContinuumCondition& c : continuum->conditions) {
    if (c.pass) continue;
    if (failed++ > 0) continue;
    std::string where;
    if (!c.failing_bands.empty()) {
      where = " in m_p in [" + StrFormat("%.9g", c.failing_bands.front().lo) + ", " +
              StrFormat("%.9g", c.failing_bands.front().hi) + "] kg";
    }
    std::fprintf(stderr, "slung: continuum certificate failed: %s is not > 0%s\n", c.name.c_str(),
                 where.c_str());
  }
  return failed;
}

struct VerifyOptions {
  std::string schedule;
  std::string masses = "0:1.5:0.05";
  double margin = 0.0;
  std::string out;
  bool quiet = false;
  std::string continuum;
  std::string moving_estimate;
  bool model_uncertainty = false;
  bool disk_margins = false;
  std::string region;  // --region-of-attraction: payload mass, kg
  int region_directions = 64;
  int region_validation = 1000;
  int jobs = 0;
  int max_masses = 10000;
  std::string controller = "var_param";
  std::vector<double> rate = {1.0, 1.0, 0.0};
  std::vector<double> leakage = {0.0, 0.0, 1.0};
};

// The analyses beyond the grid certificate, each computed only when its option is given.
struct Extras {
  std::optional<ContinuumCertificate> continuum;
  std::optional<MovingEstimateCertificate> moving;
  std::optional<std::vector<DiskMarginRow>> disk_margins;
  std::optional<std::vector<UncertaintyRow>> uncertainty;
  std::optional<RegionResult> region;
  FullLoopParameters nominal;
};

// The payload mass of --region-of-attraction: a number in [0, 10] kg.
double ParseRegionMass(const std::string& text) {
  size_t used = 0;
  double m = 0.0;
  try {
    m = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !(m >= 0.0 && m <= 10.0)) {
    throw BadInput{"--region-of-attraction: expected a payload mass in [0, 10] kg, got '" + text +
                   "'"};
  }
  return m;
}

Extras ComputeExtras(const VerifyOptions& o, const GainSchedule& schedule,
                     const std::vector<double>& masses) {
  Extras e;
  e.nominal = NominalFullLoop(Scenario{});
  const double region_mass = o.region.empty() ? 0.0 : ParseRegionMass(o.region);
  if (!o.continuum.empty()) {
    try {
      ContinuumOptions c;
      std::tie(c.mass_min, c.mass_max) = ParseMassInterval(o.continuum);
      c.cable_length = e.nominal.cable_length;
      c.gravity = e.nominal.gravity;
      c.margin = o.margin;
      e.continuum = CertifyContinuum(schedule, c);
    } catch (const std::invalid_argument& error) {
      throw BadInput{std::string("--continuum: ") + error.what()};
    }
  }
  if (!o.moving_estimate.empty()) {
    try {
      const auto [lo, hi] = ParseMassInterval(o.moving_estimate);
      e.moving = CertifyMovingEstimate(schedule, lo, hi, o.margin, e.nominal.cable_length,
                                       e.nominal.gravity);
    } catch (const std::invalid_argument& error) {
      throw BadInput{std::string("--moving-estimate: ") + error.what()};
    }
  }
  if (o.disk_margins) {
    e.disk_margins = DiskMargins(schedule, masses, e.nominal.cable_length, e.nominal.gravity);
  }
  if (o.model_uncertainty) e.uncertainty = ModelUncertainty(schedule, masses, e.nominal, o.margin);
  if (!o.region.empty()) {
    e.region =
        RegionOfAttraction(schedule, region_mass, o.region_directions, o.region_validation, o.jobs);
  }
  return e;
}

void AddExtras(const Extras& e, double margin, nlohmann::json* json) {
  if (e.continuum) (*json)["continuum"] = ContinuumToJson(*e.continuum);
  if (e.moving) (*json)["moving_estimate"] = MovingEstimateToJson(*e.moving);
  if (e.disk_margins) (*json)["disk_margins"] = DiskMarginsToJson(*e.disk_margins);
  if (e.region) (*json)["region_of_attraction"] = RegionToJson(*e.region);
  if (e.uncertainty) {
    (*json)["model_uncertainty"] = UncertaintyToJson(*e.uncertainty, e.nominal, margin);
  }
}

void PrintExtras(const Extras& e, double margin) {
  if (e.continuum) std::printf("%s", FormatContinuumText(*e.continuum).c_str());
  if (e.moving) std::printf("%s", FormatMovingEstimateText(*e.moving).c_str());
  if (e.disk_margins) std::printf("%s", FormatDiskMarginText(*e.disk_margins).c_str());
  if (e.region) std::printf("%s", FormatRegionText(*e.region).c_str());
  if (e.uncertainty) {
    std::printf("%s", FormatUncertaintyText(*e.uncertainty, e.nominal, margin).c_str());
  }
}

// The checked inputs of a run: the mass grid, the schedule, the certificate's options and,
// with --out, the staged output that receives the JSON file.
struct VerifyInputs {
  std::vector<double> masses;
  std::unique_ptr<GainSchedule> schedule;
  CertificateOptions certificate_options;
  std::unique_ptr<StagedOutput> output;
  std::string out_name;
};

// The certificate's options of --margin, --controller, --rate and --leakage.
CertificateOptions ValidateCertificateOptions(const VerifyOptions& o) {
  if (!std::isfinite(o.margin) || o.margin < 0.0) {
    throw BadInput{"--margin: expected a finite number >= 0 (1/s), got " +
                   std::to_string(o.margin)};
  }
  CertificateOptions options;
  options.margin = o.margin;
  if (o.controller == "var_param") return options;
  if (o.controller != "disturbance_adaptive") {
    throw BadInput{"--controller: expected var_param or disturbance_adaptive, got '" +
                   o.controller + "'"};
  }
  options.disturbance_adaptive = true;
  for (int i = 0; i < 3; ++i) {
    const double c = o.rate[i], sigma = o.leakage[i];
    if (!(c >= 0.0 && c <= 100.0)) {
      throw BadInput{"--rate: expected 3 numbers in [0, 100] (1/s), got " + std::to_string(c)};
    }
    if (!(sigma >= 0.0 && sigma <= 100.0)) {
      throw BadInput{"--leakage: expected 3 numbers in [0, 100] (1/s), got " +
                     std::to_string(sigma)};
    }
    options.disturbance.rate(i) = c;
    options.disturbance.leakage(i) = sigma;
  }
  if (o.rate[2] > 0.0 && !(o.leakage[2] > 0.0)) {
    throw BadInput{
        "--leakage: expected sigma_z > 0 with c_z > 0 (a vertical force and a mass error are "
        "not separable in hover)"};
  }
  return options;
}

// Checks every option and reads the schedule; `write`: --out was given.
VerifyInputs ValidateVerifyOptions(const VerifyOptions& o, bool write) {
  if (write && o.out.empty()) throw BadInput{"--out: the output path is empty"};
  VerifyInputs in;
  in.certificate_options = ValidateCertificateOptions(o);
  try {
    in.masses = ParseMassRange(o.masses);
  } catch (const std::invalid_argument& e) {
    throw BadInput{std::string("--masses: ") + e.what()};
  }
  if (in.masses.size() > static_cast<size_t>(o.max_masses)) {
    throw BadInput{"--masses '" + o.masses + "': " + std::to_string(in.masses.size()) +
                   " masses, more than --max-masses " + std::to_string(o.max_masses) +
                   "; use a larger step or raise --max-masses (at most 100000)"};
  }
  if (!o.region.empty()) ParseRegionMass(o.region);
  try {
    in.schedule = LoadGainSchedule(o.schedule);
  } catch (const ConfigError& e) {
    throw BadInput{e.what()};
  }
  if (!write) return in;
  const std::filesystem::path out(o.out);
  if (IsExistingDirectory("--out", o.out)) {
    throw BadInput{"--out '" + o.out + "' is a directory; expected a JSON file name"};
  }
  in.out_name = out.filename().string();
  const std::string parent = out.has_parent_path() ? out.parent_path().string() : ".";
  if (!IsExistingDirectory("--out", parent)) {
    throw BadInput{"--out '" + o.out + "': the directory '" + parent + "' does not exist"};
  }
  in.output = std::make_unique<StagedOutput>(parent);
  return in;
}

// The exit code, with the reason on stderr: 4 if a grid mass or a --continuum condition is
// not certified or --moving-estimate finds no Lyapunov function.
int Verdict(const StabilityCertificate& certificate, const Extras& extras,
            const std::vector<double>& masses, bool quiet) {
  const int continuum_failures = ReportContinuumFailure(extras.continuum);
  int failed = 0;
  double first_failure = 0.0;
  for (const MassCertificate& m : certificate.masses) {
    if (m.pass) continue;
    if (failed == 0) first_failure = m.payload_mass;
    ++failed;
  }
  if (failed > 0) {
    std::fprintf(stderr,
                 "slung: verification failed: %d of %zu masses not certified (first at m_p = "
                 "%g kg)\n",
                 failed, certificate.masses.size(), first_failure);
    return static_cast<int>(kVerificationFailed);
  }
  if (continuum_failures > 0) return static_cast<int>(kVerificationFailed);
  if (extras.moving && !extras.moving->common_pass && !(extras.moving->certified_rate > 0.0)) {
    std::fprintf(stderr, "slung: moving-estimate certificate failed: no Lyapunov function found\n");
    return static_cast<int>(kVerificationFailed);
  }
  if (quiet) {
    std::printf("verified: %zu masses in [%g, %g] kg pass\n", certificate.masses.size(),
                masses.front(), masses.back());
  }
  return static_cast<int>(kOk);
}

// The options of the analyses beyond the grid certificate and of the controller certified.
void AddAnalysisOptions(CLI::App* cmd, VerifyOptions* options) {
  cmd->add_option("--continuum", options->continuum,
                  "Also prove the Routh-Hurwitz conditions (with the margin) positive at every "
                  "mass of the interval \"a:b\" kg, not only on the grid: each is a polynomial "
                  "in m on each piece of the schedule, bounded with Bernstein coefficients in "
                  "outward-rounded arithmetic; prints each condition's minimum and where, or the "
                  "bands where it fails");
  cmd->add_option("--moving-estimate", options->moving_estimate,
                  "Also search a Lyapunov function that holds while the mass estimate moves over "
                  "the interval \"a:b\" kg: a common P for A2 at every mass (any rate of "
                  "change), or else P(m) affine in m with the largest certified |dm_hat/dt| "
                  "(semidefinite programs solved with CSDP, checked in interval arithmetic)");
  cmd->add_flag("--model-uncertainty", options->model_uncertainty,
                "Also, at every mass of the grid, for the hover loop with the attitude dynamics "
                "of the default scenario (omega_att = 30 rad/s, zeta = 0.9): the smallest attitude "
                "bandwidth that keeps max Re(lambda) <= -margin, and the ranges of true cable "
                "length and quadrotor mass it tolerates while the controller assumes the nominal "
                "values");
  cmd->add_flag("--disk-margins", options->disk_margins,
                "Also, at every mass of the grid, the disk margins of the loop broken at the "
                "collective thrust and at the horizontal acceleration command: the gain range "
                "and phase each tolerates together");
  cmd->add_option("--region-of-attraction", options->region,
                  "Also estimate, at this payload mass (kg), the region of attraction of the "
                  "nonlinear hover loop (plant, attitude loop, estimator started at the true "
                  "mass): the largest sublevel set z^T P z <= c of A2's Lyapunov function from "
                  "whose sampled boundary every simulated flight recovers, validated by more "
                  "flights on and inside it, and the largest position offset and swing angle "
                  "recovered alone (EMPIRICAL: flights, not a proof)");
  cmd->add_option("--roa-directions", options->region_directions,
                  "--region-of-attraction: boundary states flown at every level tried")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_option("--roa-validation", options->region_validation,
                  "--region-of-attraction: validation flights at the final level")
      ->check(CLI::Range(0, 1000000))
      ->capture_default_str();
  cmd->add_option("--jobs,-j", options->jobs,
                  "--region-of-attraction: flights in parallel; 0: one per CPU core (the result "
                  "does not depend on it)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--controller", options->controller,
                  "var_param (A2) or disturbance_adaptive (A2 with the mass and disturbance "
                  "estimates as states, docs/disturbance.md)")
      ->capture_default_str();
  cmd->add_option("--rate", options->rate,
                  "disturbance_adaptive: adaptation rates c_x c_y c_z (1/s, each in [0, 100])")
      ->expected(3);
  cmd->add_option("--leakage", options->leakage,
                  "disturbance_adaptive: leakage sigma_x sigma_y sigma_z (1/s, each in [0, 100]; "
                  "sigma_z > 0 when c_z > 0)")
      ->expected(3);
}

}  // namespace

CommandRunner AddVerifyCommand(CLI::App& app, CommandParts parts) {
  auto options = std::make_shared<VerifyOptions>();
  CLI::App* cmd = app.add_subcommand(
      "verify",
      "Certify a gain schedule: at every payload mass of the range, evaluate the schedule, build "
      "the linear closed loop A2 (eq. 70) and report its eigenvalues, spectral abscissa, the "
      "Routh-Hurwitz conditions of its x-beta, y-alpha and z blocks with their values, and the "
      "extreme eigenvalues of the Lyapunov solution P2 (eq. 81). A mass passes when every "
      "Routh-Hurwitz condition is > 0 and max Re(lambda) <= -margin. Exit code 0 if every mass "
      "passes, 4 if any fails, 2 for bad input.");
  if (parts == CommandParts::kSummary) return nullptr;
  cmd->add_option("schedule", options->schedule,
                  "Gain schedule YAML file (type: paper or type: knots; see examples/schedules/)")
      ->required();
  cmd->add_option("--masses,-m", options->masses,
                  "Payload masses in kg: \"a:b:step\" (a, a+step, ..., b) or a single mass \"a\"")
      ->capture_default_str();
  cmd->add_option("--margin", options->margin,
                  "Required stability margin sigma >= 0 (1/s): pass needs max Re(lambda) <= "
                  "-sigma")
      ->check(NotEmpty())
      ->capture_default_str();
  CLI::Option* out_option =
      cmd->add_option("--out,-o", options->out,
                      "Also write the certificate as JSON to this file (written atomically; "
                      "nothing is written without --out)");
  cmd->add_option("--max-masses", options->max_masses,
                  "Refuse a --masses grid of more masses than this (each costs ~4 kB of JSON "
                  "and ~20 kB of memory); raise it explicitly for a finer grid")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  AddAnalysisOptions(cmd, options.get());
  cmd->add_flag("--quiet,-q", options->quiet, "Print nothing but errors and the final verdict");
  cmd->footer(
      "Exit codes: 0 every mass passes; 4 some mass is not certified (the message names the "
      "first), a --continuum condition fails, or --moving-estimate finds no Lyapunov function; "
      "2 bad input.\n\nExample:\n"
      "  slung verify examples/schedules/designed.yaml --masses 0:1.5:0.05");
  return [options, out_option]() {
    // Every input is checked before anything is computed or written.
    VerifyInputs in = ValidateVerifyOptions(*options, out_option->count() > 0);
    const Extras extras = ComputeExtras(*options, *in.schedule, in.masses);
    const StabilityCertificate certificate =
        CertifyGainSchedule(*in.schedule, in.masses, in.certificate_options);
    if (in.output) {
      nlohmann::json json = CertificateToJson(certificate);
      AddExtras(extras, options->margin, &json);
      json["schedule_file"] = options->schedule;
      json["slung"] = SlungBuildJson();
      WriteJson(in.output->Staged(in.out_name), json);
      in.output->Commit();
    }
    if (!options->quiet) {
      std::printf("%s", FormatCertificateText(certificate).c_str());
      PrintExtras(extras, options->margin);
    }
    return Verdict(certificate, extras, in.masses, options->quiet);
  };
}

}  // namespace slung::cli
