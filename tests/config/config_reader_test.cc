// The front door every configuration file passes: what yaml-cpp accepts but a configuration
// must not (duplicate keys, several documents, non-scalar keys, invalid UTF-8, absurd nesting or
// size, a directory for a file) is refused with the file and line, before any key is read.
#include "config/config_reader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>

#include "tests/common/scratch_directory.h"

namespace slung {
namespace {

using ::testing::HasSubstr;

// The message of the ConfigError parsing `yaml` raises ("" if none).
std::string ErrorOf(const std::string& yaml) {
  try {
    ConfigReader::Parse(yaml, "f.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigReaderTest, RefusesDuplicateKeysNamingBothLines) {
  EXPECT_THAT(ErrorOf("payload:\n  mass: 0.5\n  mass: -1\n"),
              HasSubstr("f.yaml: line 3: key 'mass' given twice in one mapping (first at line 2)"));
  EXPECT_THAT(ErrorOf("payload: {mass: 1}\nvehicle: {}\npayload: {mass: 2}\n"),
              HasSubstr("line 3: key 'payload' given twice"));
  EXPECT_THAT(ErrorOf("knots: [{kpl: 1, kpl: 2}]\n"), HasSubstr("key 'kpl' given twice"));
  // The same name in two different mappings is no duplicate.
  EXPECT_EQ(ErrorOf("a: {mass: 1}\nb: {mass: 1}\n"), "");
}

TEST(ConfigReaderTest, RefusesASecondDocument) {
  EXPECT_THAT(ErrorOf("payload: {mass: 1}\n---\npayload: {mass: 2}\n"),
              HasSubstr("f.yaml: expected one YAML document, found 2"));
  EXPECT_EQ(ErrorOf("---\npayload: {mass: 1}\n"), "");  // one document with its marker
}

// Found by the fuzzer: yaml-cpp 0.7's LoadAll never returns (and grows without bound) on a ','
// where a block value should start; these are malformed YAML, refused at once.
TEST(ConfigReaderTest, RefusesACommaWhereAValueShouldStart) {
  EXPECT_EQ(ErrorOf(","),
            "f.yaml: malformed YAML at line 1, column 1: unexpected ',' (or another "
            "token that cannot start a value)");
  EXPECT_THAT(ErrorOf("\"x\","), HasSubstr("f.yaml: malformed YAML at line 1, column 4"));
  EXPECT_THAT(ErrorOf("- a\n,\n"), HasSubstr("f.yaml: malformed YAML at line 2, column 1"));
  EXPECT_THAT(ErrorOf(",  payload: {mass:1,  {x: 1}: !}\n"), HasSubstr("malformed YAML"));
  EXPECT_EQ(ErrorOf("a: [1, 2]\nb: {c: 1, d: 2}\n"), "");  // commas inside flow collections
}

TEST(ConfigReaderTest, RefusesKeysThatAreNotNames) {
  EXPECT_THAT(ErrorOf("? [a, b]\n: 1\n"),
              HasSubstr("f.yaml: line 1: expected a plain name as key, got a list"));
  EXPECT_THAT(ErrorOf("payload: {mass: 1, {x: 1}: 2}\n"),
              HasSubstr("expected a plain name as key, got a mapping"));
  EXPECT_THAT(ErrorOf("overrides: {[a]: 5}\n"), HasSubstr("got a list"));
}

// Found by the fuzzer (simulate): a key of control characters passed, was written back by the
// --set merge with each one escaped, and the longer text no longer parsed (an uncaught yaml-cpp
// exception). Keys are names: printable and at most 128 characters.
TEST(ConfigReaderTest, RefusesKeysThatAreTooLongOrUnprintable) {
  EXPECT_THAT(ErrorOf("controller:\n  gain\x13\x13x: 1\n"),
              HasSubstr("f.yaml: line 2: expected a key name of at most 128 printable "
                        "characters, got a control character"));
  const auto key_of = [](size_t length) {
    std::string text(length, 'k');
    text.append(": 1\n");
    return text;
  };
  EXPECT_THAT(ErrorOf(key_of(130)),
              HasSubstr("line 1: expected a key name of at most 128 printable characters, got "
                        "130 characters"));
  EXPECT_EQ(ErrorOf(key_of(128)), "");
  EXPECT_EQ(ErrorOf("\"caf\xc3\xa9\": 1\n"), "");  // UTF-8 beyond ASCII is printable
}

TEST(ConfigReaderTest, RefusesInvalidUtf8AndKeepsValidUtf8) {
  EXPECT_THAT(ErrorOf("name: ok\nname2: \"caf\xe9\"\n"),
              HasSubstr("f.yaml: line 2: invalid UTF-8 (byte 21)"));
  EXPECT_THAT(ErrorOf("name: \"\xc0\xaf\"\n"), HasSubstr("invalid UTF-8"));       // overlong '/'
  EXPECT_THAT(ErrorOf("name: \"\xed\xa0\x80\"\n"), HasSubstr("invalid UTF-8"));   // surrogate
  EXPECT_THAT(ErrorOf("name: \"\xe2\x82\"\n"), HasSubstr("invalid UTF-8"));       // truncated
  EXPECT_THAT(ErrorOf("name: x\xf4\x90\x80\x80\n"), HasSubstr("invalid UTF-8"));  // > U+10FFFF
  const ConfigReader r = ConfigReader::Parse("name: \"café ω 🚁\"\n", "f.yaml");
  EXPECT_EQ(r.GetString("name", ""), "café ω 🚁");
}

TEST(ConfigReaderTest, RefusesAbsurdNestingAndSize) {
  // Built with a stream: GCC 12 at -O3 misreports string concatenation in loops (-Warray-bounds).
  std::ostringstream deep;
  deep << "a: ";
  for (int i = 0; i < 40; ++i) deep << '[';
  for (int i = 0; i < 40; ++i) deep << ']';
  EXPECT_THAT(ErrorOf(deep.str()), HasSubstr("nesting deeper than 32 levels"));
  // Deep enough for yaml-cpp's own guard (depth 2000), closed or not: the same message, not
  // "malformed YAML ... bad file".
  for (const bool closed : {true, false}) {
    std::ostringstream deeper;
    deeper << "a: ";
    for (int i = 0; i < 5000; ++i) deeper << "{b: ";
    deeper << "1";
    for (int i = 0; closed && i < 5000; ++i) deeper << '}';
    EXPECT_THAT(ErrorOf(deeper.str()), HasSubstr("nesting deeper than 32 levels")) << closed;
  }
  // "Billion laughs": ten levels of aliases, each ten times the one before.
  std::ostringstream laughs;
  laughs << "l0: &l0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int level = 1; level < 10; ++level) {
    laughs << "l" << level << ": &l" << level << " [";
    for (int k = 0; k < 10; ++k) laughs << (k ? ", " : "") << "*l" << level - 1;
    laughs << "]\n";
  }
  EXPECT_THAT(ErrorOf(laughs.str()), HasSubstr("more than 1000000 YAML nodes"));
}

class ConfigReaderFileTest : public test::ScratchDirectoryTest {};

TEST_F(ConfigReaderFileTest, RefusesADirectory) {
  const std::string dir = Path("scenario.yaml");
  std::filesystem::create_directories(dir);
  try {
    ConfigReader::Load(dir, "the scenario file");
    FAIL() << "a directory was read as a file";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr(dir + ": is a directory; expected the scenario file"));
  }
}

// The key tables' rule for the keys a section allows: the name directly under the section.
TEST(ConfigReaderTest, ChildNameIsTheNameDirectlyUnderTheSection) {
  EXPECT_EQ(ChildName("wind.turbulence.sigma", "wind"), "turbulence");
  EXPECT_EQ(ChildName("wind.turbulence.sigma", "wind.turbulence"), "sigma");
  EXPECT_EQ(ChildName("wind.turbulence.sigma", ""), "wind");
  EXPECT_EQ(ChildName("duration", ""), "duration");
  EXPECT_EQ(ChildName("wind", "wind"), "");          // the section itself
  EXPECT_EQ(ChildName("windy.speed", "wind"), "");   // a longer name, not a child
  EXPECT_EQ(ChildName("payload.mass", "wind"), "");  // another section
  EXPECT_EQ(ChildName("wind.turbulence", "wind.turbulence.sigma"), "");
}

}  // namespace
}  // namespace slung
