#include "reports/html.h"

#include <gtest/gtest.h>

#include <string>

namespace slung {
namespace {

TEST(HtmlTest, EscapesTheFourSpecialCharacters) {
  EXPECT_EQ(HtmlEscape("a<b> & \"c\" 'd'"), "a&lt;b&gt; &amp; &quot;c&quot; 'd'");
  EXPECT_EQ(HtmlEscape(""), "");
}

TEST(HtmlTest, Base64MatchesRfc4648Vectors) {
  EXPECT_EQ(Base64(""), "");
  EXPECT_EQ(Base64("f"), "Zg==");
  EXPECT_EQ(Base64("fo"), "Zm8=");
  EXPECT_EQ(Base64("foo"), "Zm9v");
  EXPECT_EQ(Base64("foob"), "Zm9vYg==");
  EXPECT_EQ(Base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(Base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(Base64(std::string("\xff\x00\x80", 3)), "/wCA");  // bytes above 127 and NUL
}

TEST(HtmlTest, InlineMarkdown) {
  EXPECT_EQ(InlineMarkdownToHtml("**b** *i* `c<d>` [t](u.md)"),
            "<strong>b</strong> <em>i</em> <code>c&lt;d&gt;</code> <a href=\"u.md\">t</a>");
  EXPECT_EQ(InlineMarkdownToHtml("a * b"), "a * b");
}

TEST(HtmlTest, BlockMarkdownSubset) {
  EXPECT_EQ(MarkdownToHtml("one\ntwo\n\n#### Four\n- a\n- *b*\n| h | k |\n|---|---:|\n| 1 | 2 |\n"
                           "tail"),
            "<p>one two</p>\n<h4>Four</h4>\n<ul>\n<li>a</li>\n<li><em>b</em></li>\n</ul>\n"
            "<table>\n<tr><th>h</th><th>k</th></tr>\n<tr><td>1</td><td>2</td></tr>\n</table>\n"
            "<p>tail</p>\n");
  EXPECT_EQ(MarkdownToHtml("######## deep"), "<h6>deep</h6>\n");
  EXPECT_EQ(MarkdownToHtml("| x |\n| y |"),  // no separator row: every later row is a body row
            "<table>\n<tr><th>x</th></tr>\n<tr><td>y</td></tr>\n</table>\n");
  EXPECT_EQ(MarkdownToHtml("\n  \n"), "");
}

}  // namespace
}  // namespace slung
