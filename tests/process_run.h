// The tool as a process, for the tests that run it (apps_test, batch_test): its exit
// code and what it printed, stdout and stderr together.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace holistic::testing {

struct ProcessResult {
  int code;  // the exit code; -1 when the process did not exit normally
  std::string out;
};

// Runs `prefix` + `binary` + " " + `args` through the shell (prefix: e.g. "env K=V ").
inline ProcessResult run_process(const std::string& prefix, const std::string& binary, const std::string& args) {
  const std::string cmd = prefix + binary + " " + args + " 2>&1";
  ProcessResult r{0, ""};
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return {-1, "popen failed: " + cmd};
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace holistic::testing
