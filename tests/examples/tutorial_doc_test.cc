// docs/tutorial.md shows the tutorial's program whole, so the code a reader copies is the code
// that is compiled (example_first_closed_loop) and run (the examples_first_closed_loop test).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "slung_source_paths.h"

namespace {

std::string Read(const std::string& relative) {
  std::ifstream in(std::string(SLUNG_SOURCE_DIR) + "/" + relative);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(TutorialDocTest, ShowsTheCompiledExampleVerbatim) {
  const std::string code = Read("examples/cpp/first_closed_loop.cc");
  ASSERT_FALSE(code.empty());
  EXPECT_NE(Read("docs/tutorial.md").find("```cpp\n" + code + "```\n"), std::string::npos)
      << "paste examples/cpp/first_closed_loop.cc into docs/tutorial.md's code block";
}

}  // namespace
