#pragma once
// Runs the fragsim binary with arguments and returns its exit code and its output
// (stdout and stderr together), for the tests of the command line.
#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace fragsim::testing {

struct CliResult {
  int code = -1;  ///< exit status, -1 when the process did not exit normally
  std::string output;
};

/// `env`, when given, is an environment prefix for the command (e.g. "PATH=/usr/bin").
inline CliResult run_cli(const std::string& args, const std::string& env = "") {
  const std::string cmd = (env.empty() ? "" : "env " + env + " ") + std::string(FRAGSIM_BINARY) + " " + args + " 2>&1";
  CliResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace fragsim::testing
