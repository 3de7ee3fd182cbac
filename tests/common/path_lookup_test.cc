// LookUpPath: found, missing, and a name the system refuses, none of them throwing.
#include "common/path_lookup.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "tests/common/scratch_directory.h"

namespace slung {
namespace {

using PathLookupTest = test::ScratchDirectoryTest;

TEST_F(PathLookupTest, TellsAFileADirectoryAndAMissingPathApart) {
  const std::string file = Path("a.yaml");
  std::ofstream(file) << "x: 1\n";
  const PathLookup found_file = LookUpPath(file), found_dir = LookUpPath(dir_.string());
  const PathLookup missing = LookUpPath(Path("missing.yaml"));
  EXPECT_TRUE(std::filesystem::is_regular_file(found_file.status));
  EXPECT_TRUE(std::filesystem::is_directory(found_dir.status));
  EXPECT_EQ(missing.status.type(), std::filesystem::file_type::not_found);
  EXPECT_EQ(found_file.problem, "");
  EXPECT_EQ(found_dir.problem, "");
  EXPECT_EQ(missing.problem, "");
}

// A part longer than the 255 bytes every Linux file system allows: the system's reason, no
// exception (std::filesystem::is_regular_file(path) throws here).
TEST_F(PathLookupTest, ANameTheSystemRefusesGivesItsReason) {
  const std::string name = Path(std::string(300, 'k') + "/x.yaml");
  EXPECT_THROW(static_cast<void>(std::filesystem::is_regular_file(name)),
               std::filesystem::filesystem_error);
  PathLookup found;
  ASSERT_NO_THROW(found = LookUpPath(name));
  EXPECT_NE(found.problem.find("too long"), std::string::npos) << found.problem;
  EXPECT_FALSE(std::filesystem::exists(found.status));
}

}  // namespace
}  // namespace slung
