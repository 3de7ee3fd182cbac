// Runs `slung reproduce` as a user would: progress, outputs, determinism, bad input, no gnuplot,
// and the SMC scenario keys through `slung simulate`.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "slung_source_paths.h"
#include "tests/common/cli_runner.h"
#include "tests/common/scratch_directory.h"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

using ::slung::test::CommandResult;
using ::slung::test::RunCommand;
using ::slung::test::Shell;
using ::slung::test::Slung;
using ::slung::test::Slurp;

int Lines(const std::string& text) {
  int n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

class SlungReproduceTest : public slung::test::ScratchDirectoryTest {
 protected:
  std::string Out(const std::string& name = "out") const { return (dir_ / name).string(); }
};

TEST_F(SlungReproduceTest, HelpListsTheCasesAndOutputs) {
  const CommandResult help = Slung("reproduce --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_THAT(help.output, HasSubstr("table3.csv"));
  EXPECT_THAT(help.output, HasSubstr("report.html"));
  EXPECT_THAT(help.output, HasSubstr("p2p-0.5, p2p-1, helix-0.5, helix-1"));
  EXPECT_THAT(Slung("--help").output, HasSubstr("reproduce"));
}

TEST_F(SlungReproduceTest, UnknownCaseIsBadInputAndWritesNothing) {
  const CommandResult run = Slung("reproduce --cases p2p-0.5,circle --out " + Out());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_THAT(run.output, HasSubstr("unknown case 'circle'"));
  EXPECT_THAT(run.output, HasSubstr("valid: p2p-0.5, p2p-1, helix-0.5, helix-1"));
  EXPECT_FALSE(fs::exists(Out()));
}

TEST_F(SlungReproduceTest, UnwritableOutputIsBadInput) {
  std::ofstream(dir_ / "a-file") << "not a directory\n";
  const CommandResult run = Slung("reproduce --cases p2p-1 --out " + (dir_ / "a-file").string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_THAT(run.output, HasSubstr("a-file"));
  const CommandResult nested =
      Slung("reproduce --cases p2p-1 --out " + (dir_ / "a-file" / "sub").string());
  EXPECT_EQ(nested.exit_code, 2) << nested.output;
  EXPECT_THAT(nested.output, HasSubstr("cannot create output directory"));
  EXPECT_THAT(Slung("reproduce --jobs -1 --out " + Out()).exit_code, 2);
}

// Without gnuplot: exit 0, a warning, the CSV and the reports, and no figures.
TEST_F(SlungReproduceTest, MissingGnuplotStillWritesTableAndReport) {
  const CommandResult run =
      Slung("reproduce --cases p2p-1 --out " + Out(), "SLUNG_GNUPLOT=/nonexistent/gnuplot");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("warning"));
  EXPECT_THAT(run.output, HasSubstr("/nonexistent/gnuplot"));
  EXPECT_EQ(Lines(Slurp(fs::path(Out()) / "table3.csv")), 6);
  EXPECT_THAT(Slurp(fs::path(Out()) / "report.md"), HasSubstr("Figures skipped"));
  EXPECT_THAT(Slurp(fs::path(Out()) / "report.html"), HasSubstr("Figures skipped"));
  EXPECT_FALSE(fs::exists(fs::path(Out()) / "figures"));
}

// The output set is committed whole: a write that fails half-way (a file-size limit, as a full
// disk would) leaves the previous --out exactly as it was and no staging directory; a success
// replaces the old files and the old runs/ whole and keeps files it does not write.
TEST_F(SlungReproduceTest, OutputSetIsCommittedWholeOrNotAtAll) {
  const auto tree = [](const fs::path& root) {
    std::set<std::string> names;
    for (const auto& e : fs::recursive_directory_iterator(root)) {
      names.insert(fs::relative(e.path(), root).string());
    }
    return names;
  };
  fs::create_directories(fs::path(Out()) / "runs");
  std::ofstream(fs::path(Out()) / "table3.csv") << "old table\n";
  std::ofstream(fs::path(Out()) / "runs" / "old.csv") << "old run\n";
  std::ofstream(fs::path(Out()) / "notes.txt") << "mine\n";
  const std::set<std::string> before = tree(dir_);
  const CommandResult failed = Shell(
      "trap '' XFSZ; ulimit -f 4; SLUNG_GNUPLOT=/nonexistent/gnuplot $SLUNG reproduce "
      "--cases p2p-1 --out " +
      Out());
  EXPECT_EQ(failed.exit_code, 2) << failed.output;
  EXPECT_THAT(failed.output, HasSubstr("File too large"));
  EXPECT_THAT(failed.output, HasSubstr(Out() + "/"));
  EXPECT_THAT(failed.output, Not(HasSubstr(".slung-stage")));
  EXPECT_EQ(tree(dir_), before);
  EXPECT_EQ(Slurp(fs::path(Out()) / "table3.csv"), "old table\n");

  const CommandResult run =
      Slung("reproduce --cases p2p-1 --out " + Out(), "SLUNG_GNUPLOT=/nonexistent/gnuplot");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(Lines(Slurp(fs::path(Out()) / "table3.csv")), 6);
  EXPECT_EQ(Slurp(fs::path(Out()) / "notes.txt"), "mine\n");
  EXPECT_FALSE(fs::exists(fs::path(Out()) / "runs" / "old.csv")) << "runs/ replaced whole";
  EXPECT_FALSE(fs::is_empty(fs::path(Out()) / "runs"));
  for (const std::string& name : tree(dir_))
    EXPECT_EQ(name.find(".slung-stage"), std::string::npos) << name;
}

// The whole reproduction: progress for every flight, 20 cells, the report's path printed last,
// figures embedded in the HTML; a second run (with another thread count) gives the same table.
TEST_F(SlungReproduceTest, FullRunIsDeterministic) {
  const CommandResult first = Slung("reproduce --jobs 2 --out " + Out("a"));
  ASSERT_EQ(first.exit_code, 0) << first.output;
  for (const char* step :
       {"[1/8]", "[2/8]", "[3/8]", "[4/8]", "[5/8]", "[6/8]", "[7/8]", "[8/8]"}) {
    EXPECT_THAT(first.output, HasSubstr(step));
  }
  const std::string last_line = [&] {
    std::string s = first.output.substr(0, first.output.size() - 1);
    return s.substr(s.rfind('\n') + 1);
  }();
  EXPECT_EQ(last_line, (fs::path(Out("a")) / "report.html").string());
  const std::string table = Slurp(fs::path(Out("a")) / "table3.csv");
  EXPECT_EQ(Lines(table), 21);
  const std::string html = Slurp(fs::path(Out("a")) / "report.html");
  EXPECT_THAT(html, HasSubstr("of 20 cells of Table 3"));
  // The design section with the shipped schedule (found relative to the working directory).
  EXPECT_THAT(html, HasSubstr("<h2>Designed gain schedule against Table 2</h2>"));
  EXPECT_THAT(html, HasSubstr("Summed IAE of the 4 cases"));
  EXPECT_THAT(html, HasSubstr("Table 2: NOT certified"));
  EXPECT_THAT(first.output, HasSubstr("design section: summed IAE"));
  // The wind comparison: both wind scenarios, each by the three controllers.
  EXPECT_THAT(html, HasSubstr("<h2>Beyond the paper: the controllers in wind</h2>"));
  EXPECT_THAT(first.output, HasSubstr("wind: gusty-wind smc done"));
  if (!fs::exists(fs::path(Out("a")) / "figures")) {
    EXPECT_THAT(first.output, HasSubstr("warning"));  // no gnuplot on this machine
  } else {
    // 12 paper figures (3 per case) and 3 of the design section; other sections add their own.
    // One animation per case, linked from the report; the log counts the files written.
    int paper = 0, design = 0, png = 0, gif = 0;
    for (const auto& entry : fs::directory_iterator(fs::path(Out("a")) / "figures")) {
      const std::string name = entry.path().filename().string();
      const bool is_png = entry.path().extension() == ".png";
      png += is_png;
      gif += entry.path().extension() == ".gif";
      paper += is_png && (name.rfind("p2p-", 0) == 0 || name.rfind("helix-", 0) == 0);
      design += name.rfind("design-", 0) == 0;
    }
    EXPECT_EQ(paper, 12);
    EXPECT_EQ(design, 3);
    EXPECT_EQ(gif, 4);
    EXPECT_THAT(Slurp(fs::path(Out("a")) / "report.md"),
                HasSubstr("](figures/p2p-1-animation.gif)"));
    EXPECT_THAT(first.output,
                HasSubstr(std::to_string(png) + " figures (12 paper, " + std::to_string(png - 12) +
                          " in the other sections), 4 "
                          "animations"));
    EXPECT_THAT(Slurp(fs::path(Out("a")) / "report.md"), HasSubstr("](figures/design-poles.png)"));
    EXPECT_THAT(html, HasSubstr("src=\"data:image/png;base64,"));
    EXPECT_THAT(Slurp(fs::path(Out("a")) / "report.md"),
                HasSubstr("](figures/p2p-0.5-a-position-swing.png)"));
  }
  const CommandResult second = Slung("reproduce --jobs 1 --no-figures -q --out " + Out("b"));
  ASSERT_EQ(second.exit_code, 0) << second.output;
  EXPECT_THAT(second.output, Not(HasSubstr("[1/8]")));
  EXPECT_EQ(Slurp(fs::path(Out("b")) / "table3.csv"), table);
  // The design section does not depend on the thread count either (figures aside).
  const auto section = [](const std::string& md) {
    const size_t a = md.find("## Designed gain schedule against Table 2");
    return md.substr(a, md.find("## Parameters") - a);
  };
  const std::string md_a = Slurp(fs::path(Out("a")) / "report.md");
  const std::string md_b = Slurp(fs::path(Out("b")) / "report.md");
  EXPECT_EQ(section(md_a).substr(0, section(md_a).find("![")),
            section(md_b).substr(0, section(md_b).find("Figures (gains")));
}

// --designed-schedule: a bad or missing file is bad input (exit 2, file and key named, nothing
// written); --no-design leaves the section out; a named file is used as given.
TEST_F(SlungReproduceTest, DesignedScheduleOption) {
  const fs::path bad = dir_ / "bad.yaml";
  std::ofstream(bad) << "type: knots\nknots:\n  - {mass: 0, kpq: [1, 1, 6], kdq: [3, 3, 7], "
                        "kpl: [0, 0], kdl: [0, 0], km: -1}\n";
  CommandResult run =
      Slung("reproduce --cases p2p-1 --designed-schedule " + bad.string() + " --out " + Out());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_THAT(run.output, HasSubstr("bad.yaml"));
  EXPECT_THAT(run.output, HasSubstr("km"));
  EXPECT_FALSE(fs::exists(Out()));
  run = Slung("reproduce --cases p2p-1 --designed-schedule " + (dir_ / "none.yaml").string() +
              " --out " + Out());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_THAT(run.output, HasSubstr("none.yaml"));
  EXPECT_FALSE(fs::exists(Out()));
  EXPECT_EQ(Slung("reproduce --no-design --designed-schedule x.yaml --out " + Out()).exit_code, 2);

  run = Slung("reproduce --cases p2p-1 --no-figures --no-design --out " + Out("none"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(Slurp(fs::path(Out("none")) / "report.md"), Not(HasSubstr("Designed gain")));
  // The guarantees section is there with Table 2 alone, and --no-guarantees leaves it out.
  EXPECT_THAT(Slurp(fs::path(Out("none")) / "report.md"),
              HasSubstr("## Guarantees: what is proven for each schedule\n\nThe flights above show "
                        "what happened in 1 flight per schedule"));
  run =
      Slung("reproduce --cases p2p-1 --no-figures --no-design --no-guarantees --out " + Out("nog"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(Slurp(fs::path(Out("nog")) / "report.md"), Not(HasSubstr("## Guarantees")));

  // Table 2 as the "designed" schedule: no reduction, and both fail at 0 kg.
  run = Slung(
      "reproduce --cases p2p-1 --no-figures --designed-schedule "
      "examples/schedules/paper-table2.yaml --out " +
      Out("t2"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string md = Slurp(fs::path(Out("t2")) / "report.md");
  EXPECT_THAT(md, HasSubstr("`examples/schedules/paper-table2.yaml`"));
  EXPECT_THAT(md, HasSubstr("**0.0 % lower**"));
  EXPECT_THAT(md, HasSubstr("**Designed: NOT certified**"));
}

// Without a schedule in the working directory or the binary's source tree, the section says it
// was skipped and why, and the run succeeds.
TEST_F(SlungReproduceTest, DesignSectionSkippedWithoutASchedule) {
  const fs::path bin = dir_ / "tree" / "build" / "bin";
  fs::create_directories(bin);
  fs::copy_file(fs::path(SLUNG_BINARY_DIR) / "bin" / "slung", bin / "slung");
  const CommandResult run = RunCommand("cd " + dir_.string() + " && " + (bin / "slung").string() +
                                       " reproduce --cases p2p-1 --no-figures --out " + Out());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string& output = run.output;
  EXPECT_THAT(output, HasSubstr("design section skipped"));
  const std::string md = Slurp(fs::path(Out()) / "report.md");
  EXPECT_THAT(md, HasSubstr("## Designed gain schedule against Table 2\n\n**Skipped:** no "
                            "--designed-schedule was given"));
}

// The SMC baseline as a scenario for `slung simulate`: the keys, their resolution in
// summary.json and their errors.
TEST_F(SlungReproduceTest, SmcScenarioKeys) {
  const fs::path yaml = dir_ / "smc.yaml";
  std::ofstream(yaml) << "controller:\n  type: smc\n  smc:\n    switching_gain: [1, 1, 6]\n"
                         "    shaper: {type: zv}\nsimulation: {duration: 2}\n";
  const CommandResult run = Slung("simulate " + yaml.string() + " -q --out " + Out());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const auto summary = nlohmann::json::parse(Slurp(fs::path(Out()) / "summary.json"));
  const auto& smc = summary["scenario"]["controller"]["smc"];
  EXPECT_EQ(smc["tuning"], "match_var_param");
  EXPECT_EQ(smc["shaper"]["type"], "zv");
  EXPECT_EQ(smc["shaper"]["amplitudes"].size(), 2u);
  EXPECT_EQ(smc["switching_gain"][2], 6.0);

  std::ofstream(yaml) << "controller:\n  type: smc\n  smc: {position_bandwidth: 1}\n";
  CommandResult bad = Slung("simulate " + yaml.string() + " --out " + Out("bad"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.output, HasSubstr("controller.smc.position_bandwidth"));
  EXPECT_THAT(bad.output, HasSubstr("tuning: manual"));

  std::ofstream(yaml) << "controller:\n  type: smc\n  smc:\n    tuning: manual\n"
                         "    swing_damping: 1.5\n";
  bad = Slung("simulate " + yaml.string() + " --out " + Out("bad"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.output, HasSubstr("controller.smc.swing_damping"));

  std::ofstream(yaml) << "controller:\n  type: smc\n  smc: {shaper: {type: zvd, frequency: 0}}\n";
  bad = Slung("simulate " + yaml.string() + " --out " + Out("bad"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.output, HasSubstr("controller.smc.shaper.frequency"));
  EXPECT_FALSE(fs::exists(Out("bad")));
}

}  // namespace
