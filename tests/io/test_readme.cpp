// The configuration reference in README.md is the one the code generates: a key added,
// renamed or given a new default fails here until the README says so.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "fragsim/config.hpp"

namespace fragsim {
namespace {

TEST(Readme, ConfigurationReferenceMatchesTheCode) {
  std::ifstream in(std::string(FRAGSIM_SOURCE_DIR) + "/README.md");
  ASSERT_TRUE(in) << "README.md not found";
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string table = config_reference_markdown();
  EXPECT_NE(ss.str().find(table), std::string::npos)
      << "README.md's configuration reference differs from `fragsim config-reference`; paste its output:\n"
      << table;
}

}  // namespace
}  // namespace fragsim
