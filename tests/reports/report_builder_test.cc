#include "reports/report_builder.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "common/atomic_file.h"
#include "tests/common/scratch_directory.h"

namespace slung {
namespace {

namespace fs = std::filesystem;

using ReportBuilderTest = test::ScratchDirectoryTest;

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(ReportBuilder, MarkdownAndHtmlFromTheSameCalls) {
  ReportBuilder r("T <1>");
  r.Heading(2, "Sec *a*");
  r.Paragraph("Text `x`.");
  r.Bullets({"one", "two"});
  r.Table({"name", "v"}, {{"a", "yes"}, {"b", "no"}});
  r.Code("s & t", "{\"k\": 1}");
  EXPECT_EQ(r.markdown(),
            "# T <1>\n\n## Sec *a*\n\nText `x`.\n\n- one\n- two\n\n| name | v |\n|---|---:|\n"
            "| a | yes |\n| b | no |\n\n<details><summary>s & t</summary>\n\n```json\n"
            "{\"k\": 1}\n```\n\n</details>\n\n");
  const std::string html = r.html();
  EXPECT_EQ(html.rfind("<!DOCTYPE html>\n", 0), 0u);
  EXPECT_TRUE(Contains(html, "<title>T &lt;1&gt;</title>"));
  EXPECT_TRUE(Contains(html,
                       "<h1>T &lt;1&gt;</h1>\n<h2>Sec <em>a</em></h2>\n"
                       "<p>Text <code>x</code>.</p>\n<ul>\n<li>one</li>\n<li>two</li>\n"
                       "</ul>\n<table>\n<tr><th>name</th><th>v</th></tr>\n"
                       "<tr><td>a</td><td><span class=\"yes\">yes</span></td></tr>\n"
                       "<tr><td>b</td><td><span class=\"no\">no</span></td></tr>\n"
                       "</table>\n<details><summary>s &amp; t</summary><pre>"
                       "{&quot;k&quot;: 1}</pre></details>\n</body>\n</html>\n"));
}

TEST(ReportBuilder, MarkdownBodyIsVerbatimWithOneBlankLineAfter) {
  ReportBuilder r("T");
  r.Markdown("para\n\n\n");
  r.Markdown("");
  EXPECT_EQ(r.markdown(), "# T\n\npara\n\n\n\n");
  EXPECT_TRUE(Contains(r.html(), "<h1>T</h1>\n<p>para</p>\n</body>"));
}

TEST_F(ReportBuilderTest, SectionEmbedsItsFiguresAndStatesMissingOnes) {
  fs::create_directories(dir_ / "figures");
  WriteFileAtomically((dir_ / "figures" / "a.png").string(), "foo");  // base64: Zm9v
  ReportBuilder r("T");
  r.Section({"S", "Body.", {{"figures/a.png", "cap *a*"}, {"figures/b.png", "gone"}}},
            dir_.string());
  EXPECT_EQ(r.markdown(),
            "# T\n\n## S\n\nBody.\n\n![cap *a*](figures/a.png)\n\n*cap *a**\n\n"
            "*Figure `figures/b.png` is missing:* gone\n\n");
  EXPECT_TRUE(Contains(r.html(),
                       "<h2>S</h2>\n<p>Body.</p>\n<figure><img alt=\"cap *a*\" "
                       "src=\"data:image/png;base64,Zm9v\"><figcaption>cap <em>a</em>"
                       "</figcaption></figure>\n<p><em>Figure <code>figures/b.png</code> is "
                       "missing:</em> gone</p>\n"));
}

}  // namespace
}  // namespace slung
