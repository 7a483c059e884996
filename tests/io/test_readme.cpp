// The configuration reference in README.md is the one the code generates: a key added,
// renamed or given a new default fails here until the README says so. And the README's first
// run does what it says: its command runs, and writes the files its next line lists.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <iterator>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "fragsim/config/config.hpp"
#include "run_cli.hpp"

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

std::string readme() {
  std::ifstream in(std::string(FRAGSIM_SOURCE_DIR) + "/README.md");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Readme, TheFirstRunRunsAndWritesTheFilesItLists) {
  const std::string text = readme();
  const std::size_t section = text.find("\n## First run\n");
  ASSERT_NE(section, std::string::npos) << "README.md has no \"First run\" section";
  // It comes right after the two commands, before everything else.
  EXPECT_LT(text.find("\n## Two commands\n"), section);
  EXPECT_EQ(text.find("\n## ", text.find("\n## Two commands\n") + 1), section);
  const std::size_t begin = text.find("```sh\n", section) + 6, end = text.find("```", begin);
  std::istringstream block(text.substr(begin, end - begin));
  std::string run, ls;
  std::getline(block, run);
  std::getline(block, ls);
  ASSERT_EQ(run.rfind("build/release/fragsim run ", 0), 0u) << run;
  ASSERT_EQ(ls.rfind("ls runs/first", 0), 0u) << ls;
  const std::size_t lines = 2 + static_cast<std::size_t>(std::count(std::istreambuf_iterator<char>(block),
                                                                     std::istreambuf_iterator<char>(), '\n'));
  EXPECT_LE(lines, 5u);  // five lines at most
  // The command, on this build, into a folder of its own.
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / ("fragsim_readme_first_" + std::to_string(::getpid()));
  std::filesystem::remove_all(out);
  std::string args = run.substr(std::string("build/release/fragsim ").size());
  args = std::regex_replace(args, std::regex("examples/"), std::string(FRAGSIM_SOURCE_DIR) + "/examples/");
  args = std::regex_replace(args, std::regex("runs/first"), out.string());
  const auto res = testing::run_cli(args + " -q");
  ASSERT_EQ(res.code, 0) << args << "\n" << res.output;
  // Every file the ls line's comment names is there.
  const std::string listed = ls.substr(ls.find('#') + 1);
  std::smatch m;
  int names = 0;
  for (auto it = listed.cbegin(); std::regex_search(it, listed.cend(), m, std::regex(R"(([a-z]+\.[a-z]+|[a-z]+/))")); it = m.suffix().first) {
    ++names;
    EXPECT_TRUE(std::filesystem::exists(out / m[1].str())) << m[1] << " is listed but not written";
  }
  EXPECT_GE(names, 6);
  EXPECT_NE(text.find("runs/first/viewer.html", begin), std::string::npos);  // how to open the viewer
  std::filesystem::remove_all(out);
}

}  // namespace
}  // namespace fragsim
