// The reproduction of Table 3: cases, scenarios, table3.csv, determinism, the report without
// gnuplot.
#include "reports/reproduction.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/metrics.h"
#include "analysis/time_series_csv.h"
#include "common/atomic_file.h"
#include "config/config_error.h"
#include "config/scenario.h"
#include "reports/reproduction_job.h"
#include "reports/reproduction_report.h"
#include "slung_source_paths.h"
#include "tests/common/scratch_directory.h"

namespace slung {
namespace {

namespace fs = std::filesystem;

std::vector<std::vector<std::string>> ParseCsvRows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::istringstream l(line);
    std::string cell;
    while (std::getline(l, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

class ReproductionTest : public slung::test::ScratchDirectoryTest {
 protected:
};

TEST(ReproductionOptionsTest, UnknownCaseIsRejectedWithTheValidNames) {
  ReproductionOptions options;
  options.cases = {"p2p-0.5", "p2p-2"};
  try {
    RunReproduction(options);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("p2p-2"), std::string::npos) << what;
    EXPECT_NE(what.find(PaperCaseNames()), std::string::npos) << what;
  }
}

// The job reads and checks every input in its constructor, before anything is flown.
TEST(ReproductionJobTest, InputsAreCheckedBeforeAnyFlight) {
  ReproductionJobOptions options;
  options.cases = {"p2p-1", "circle"};
  EXPECT_THROW(ReproductionJob{options}, std::invalid_argument);
  options.cases = {};
  options.design = false;
  options.designed_schedule = "examples/schedules/designed.yaml";
  EXPECT_THROW(ReproductionJob{options}, std::invalid_argument);
  options = {};
  options.conditions = false;
  options.condition_files = {"examples/scenarios/gusty-wind.yaml"};
  EXPECT_THROW(ReproductionJob{options}, std::invalid_argument);
  options = {};
  options.designed_schedule = "/nonexistent/schedule.yaml";
  try {
    ReproductionJob job(options);
    ADD_FAILURE() << "a missing schedule was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/schedule.yaml"), std::string::npos);
  }
  // The default schedule is found under a search root, or the section will say it is missing.
  options = {};
  options.search_roots = {"/nonexistent", SLUNG_SOURCE_DIR};
  EXPECT_EQ(ReproductionJob(options).designed_schedule_file(),
            std::string(SLUNG_SOURCE_DIR) + "/examples/schedules/designed.yaml");
  // The guarantees section also certifies the constrained design next to the default one,
  // unless the design section is off or names its own schedule.
  EXPECT_EQ(ReproductionJob(options).constrained_schedule_file(),
            std::string(SLUNG_SOURCE_DIR) + "/examples/schedules/designed-constrained.yaml");
  options.design = false;
  EXPECT_EQ(ReproductionJob(options).constrained_schedule_file(), "");
  options.design = true;
  options.designed_schedule = std::string(SLUNG_SOURCE_DIR) + "/examples/schedules/designed.yaml";
  EXPECT_EQ(ReproductionJob(options).constrained_schedule_file(), "");
  options = {};
  options.search_roots = {"/nonexistent"};
  EXPECT_EQ(ReproductionJob(options).designed_schedule_file(), "");
  EXPECT_EQ(ReproductionJob(options).constrained_schedule_file(), "");
}

TEST(Table3AgreementTest, CountsTheCellsOnThePapersSideOfOne) {
  ReproductionCase a;
  a.paper = PaperCases()[0];  // paper η: 0.65, 0.65, 0.51, 2.30, 2.30
  a.eta = {0.5, 2.0, 0.99, 1.5, 0.8};
  EXPECT_EQ(ChannelEta(a.eta, 3), 1.5);
  EXPECT_TRUE(SameSideAsPaper(a, 0));
  EXPECT_FALSE(SameSideAsPaper(a, 1));
  EXPECT_FALSE(SameSideAsPaper(a, 4));
  ReproductionCase b;
  b.paper = PaperCases()[2];          // paper η: 0.04, 0.03, 0.39, 0.52, 0.74
  b.eta = {0.1, 0.1, 0.1, 0.1, 1.0};  // η = 1 counts as the SMC's side
  const Table3Agreement agreement = CountTable3Agreement({a, b});
  EXPECT_EQ(agreement.total, 10);
  EXPECT_EQ(agreement.same, 3 + 4);
  EXPECT_EQ(CountTable3Agreement({}).total, 0);
}

// All four cases with both controllers: table3.csv has the 20 cells of Table 3, each η the
// ratio of the IAEs recomputed from the written run logs (read back from CSV), the paper's value
// beside it, and a same-side flag consistent with both.
TEST_F(ReproductionTest, FourCasesGiveTwentyCellsConsistentWithTheRunLogs) {
  std::vector<std::string> progress;
  ReproductionOptions options;
  options.jobs = 2;
  options.progress = [&](const std::string& m) { progress.push_back(m); };
  const std::vector<ReproductionCase> cases = RunReproduction(options);
  ASSERT_EQ(cases.size(), 4u);
  EXPECT_EQ(progress.size(), 8u);
  EXPECT_EQ(progress.back().rfind("[8/8]", 0), 0u) << progress.back();

  ReportOptions report;
  report.figures = false;
  const ReportFiles files = WriteReproductionReport(cases, dir_.string(), report);
  EXPECT_TRUE(files.figures_skipped);
  const auto rows = ParseCsvRows(ReadFile(files.table3));
  ASSERT_EQ(rows.size(), 21u);
  ASSERT_EQ(rows[0].size(), 11u);
  EXPECT_EQ(rows[0][6], "eta_measured");
  std::map<std::string, RunMetrics> metrics;  // "<case>-<controller>" from the CSV logs
  for (const ReproductionCase& rc : cases) {
    for (const std::string controller : {"var_param", "smc"}) {
      MetricsOptions mo;
      mo.payload_mass = rc.paper.payload_mass;
      const std::string key = rc.paper.name + "-" + controller;
      metrics[key] = ComputeRunMetrics(ReadCsv((dir_ / "runs" / (key + ".csv")).string()), mo);
    }
  }
  const std::vector<std::string> channels = {"x", "y", "z", "alpha", "beta"};
  int same = 0;
  for (size_t i = 1; i < rows.size(); ++i) {
    const auto& row = rows[i];
    ASSERT_EQ(row.size(), 11u) << i;
    const int ch =
        static_cast<int>(std::find(channels.begin(), channels.end(), row[0]) - channels.begin());
    ASSERT_LT(ch, 5) << row[0];
    const auto pick = [&](const RunMetrics& m) {
      const ChannelMetrics* c[5] = {&m.x, &m.y, &m.z, &m.alpha, &m.beta};
      return c[ch]->iae;
    };
    const double iae_var = pick(metrics.at(row[1] + "-var_param"));
    const double iae_smc = pick(metrics.at(row[1] + "-smc"));
    const double eta = std::stod(row[6]);
    // CSV logs carry 10 significant digits and η 4 decimals.
    EXPECT_NEAR(eta, iae_var / iae_smc, 6e-5) << row[0] << " " << row[1];
    EXPECT_NEAR(std::stod(row[4]), iae_var, 1e-5 * iae_var);
    const auto& pc = *std::find_if(PaperCases().begin(), PaperCases().end(),
                                   [&](const PaperCase& c) { return c.name == row[1]; });
    EXPECT_DOUBLE_EQ(std::stod(row[7]), pc.paper_eta[ch]);
    const bool same_side = (eta < 1.0) == (pc.paper_eta[ch] < 1.0);
    EXPECT_EQ(row[10], same_side ? "yes" : "no");
    EXPECT_EQ(row[8], eta < 1.0 ? "var-param" : "SMC");
    same += same_side;
  }
  EXPECT_EQ(CountTable3Agreement(cases).same, same);
  EXPECT_EQ(CountTable3Agreement(cases).total, 20);
  // The report states the count plainly.
  const std::string md = ReadFile(files.markdown);
  EXPECT_NE(md.find("**" + std::to_string(same) + " of 20 cells"), std::string::npos);
  EXPECT_NE(md.find("Figures skipped"), std::string::npos);
  const std::string html = ReadFile(files.html);
  EXPECT_NE(html.find("<table>"), std::string::npos);
  EXPECT_NE(html.find("</html>"), std::string::npos);
  EXPECT_EQ(files.runs.size(), 8u);
}

// The same cells whatever the number of threads, and on a second run.
TEST_F(ReproductionTest, ResultsDoNotDependOnThreadCount) {
  ReproductionOptions options;
  options.cases = {"helix-1", "p2p-0.5"};  // not the table order: order is kept as given
  options.jobs = 1;
  const std::string serial = FormatTable3Csv(RunReproduction(options));
  options.jobs = 4;
  const std::vector<ReproductionCase> parallel = RunReproduction(options);
  EXPECT_EQ(FormatTable3Csv(parallel), serial);
  EXPECT_EQ(parallel[0].paper.name, "helix-1");
  EXPECT_EQ(ParseCsvRows(serial).size(), 11u);
}

// Without gnuplot the CSV, the logs and the Markdown/HTML report are still written, and the
// report says that the figures were skipped and why.
TEST_F(ReproductionTest, MissingGnuplotSkipsOnlyTheFigures) {
  ReproductionOptions options;
  options.cases = {"p2p-1"};
  const std::vector<ReproductionCase> cases = RunReproduction(options);
  const char* old = std::getenv("SLUNG_GNUPLOT");
  const std::string saved = old ? old : "";
  ::setenv("SLUNG_GNUPLOT", "/nonexistent/gnuplot", 1);
  ReportFiles files;
  try {
    files = WriteReproductionReport(cases, dir_.string(), ReportOptions{});
  } catch (...) {
    old ? ::setenv("SLUNG_GNUPLOT", saved.c_str(), 1) : ::unsetenv("SLUNG_GNUPLOT");
    throw;
  }
  old ? ::setenv("SLUNG_GNUPLOT", saved.c_str(), 1) : ::unsetenv("SLUNG_GNUPLOT");
  EXPECT_TRUE(files.figures_skipped);
  EXPECT_TRUE(files.figures.empty());
  EXPECT_NE(files.figures_note.find("/nonexistent/gnuplot"), std::string::npos);
  EXPECT_TRUE(fs::exists(files.table3));
  EXPECT_EQ(ParseCsvRows(ReadFile(files.table3)).size(), 6u);
  const std::string md = ReadFile(files.markdown);
  EXPECT_NE(md.find("Figures skipped"), std::string::npos);
  EXPECT_NE(md.find("/nonexistent/gnuplot"), std::string::npos);
  EXPECT_EQ(md.find("figures/"), std::string::npos);  // no links to PNGs that do not exist
  EXPECT_TRUE(fs::exists(files.html));
  EXPECT_FALSE(fs::exists(dir_ / "figures"));
}

// Extra sections (ReportOptions::sections): placed after the paper's figures and before
// "Parameters", the body verbatim in Markdown and rendered in HTML, figures embedded, a missing
// figure stated.
TEST_F(ReproductionTest, ExtraSectionsAreAppendedInOrder) {
  ReproductionOptions options;
  options.cases = {"p2p-1"};
  const std::vector<ReproductionCase> cases = RunReproduction(options);
  fs::create_directories(dir_ / "figures");
  WriteFileAtomically((dir_ / "figures" / "extra.png").string(), "abc");  // base64: YWJj
  ReportOptions report;
  report.figures = false;
  const std::string body =
      "Intro with **bold** and `code`.\n\n### Sub heading\n\n- first item\n- second item\n\n"
      "| a | b |\n|---|---:|\n| 1 | 2 |\n| 3 | 4 |\n\nLast paragraph\ncontinued.";
  report.sections.push_back(
      {"Extra one", body, {{"figures/extra.png", "the caption"}, {"figures/none.png", "gone"}}});
  report.sections.push_back({"Extra two", "Second body.", {}});
  const ReportFiles files = WriteReproductionReport(cases, dir_.string(), report);

  const std::string md = ReadFile(files.markdown);
  const size_t figures = md.find("## Figures (paper Figs. 3–6)");
  const size_t one = md.find("## Extra one\n\n" + body + "\n");
  const size_t two = md.find("## Extra two\n\nSecond body.");
  const size_t parameters = md.find("## Parameters");
  ASSERT_NE(one, std::string::npos) << md;
  ASSERT_NE(two, std::string::npos);
  EXPECT_LT(figures, one);
  EXPECT_LT(one, two);
  EXPECT_LT(two, parameters);
  EXPECT_NE(md.find("![the caption](figures/extra.png)"), std::string::npos);
  EXPECT_NE(md.find("`figures/none.png` is missing"), std::string::npos);

  const std::string html = ReadFile(files.html);
  EXPECT_NE(html.find("<h2>Extra one</h2>\n<p>Intro with <strong>bold</strong> and "
                      "<code>code</code>.</p>\n<h3>Sub heading</h3>\n<ul>\n<li>first item</li>\n"
                      "<li>second item</li>\n</ul>\n<table>\n<tr><th>a</th><th>b</th></tr>\n"
                      "<tr><td>1</td><td>2</td></tr>\n<tr><td>3</td><td>4</td></tr>\n</table>\n"
                      "<p>Last paragraph continued.</p>\n"),
            std::string::npos)
      << html;
  EXPECT_NE(html.find("src=\"data:image/png;base64,YWJj\""), std::string::npos);
  EXPECT_NE(html.find("<h2>Extra two</h2>\n<p>Second body.</p>"), std::string::npos);
}

}  // namespace
}  // namespace slung
