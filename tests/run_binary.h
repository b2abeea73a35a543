// Runs the built `adaptune` binary through the shell for end-to-end tests.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace adaptune::test {

struct ProcessResult {
  int code = -1;    // exit status, -1 if the process did not exit normally
  std::string out;  // captured stdout (and stderr when merged)
};

// Runs the shell command `command`, capturing its stdout (redirections are the command's).
inline ProcessResult RunShell(const std::string& command) {
  ProcessResult r;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return r;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof(buffer), pipe)) > 0;)
    r.out.append(buffer, n);
  const int status = ::pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// Runs `ADAPTUNE_CLI_PATH ARGS` (ARGS already shell-quoted as needed), capturing stdout; stderr is
// merged into it when `merge_stderr`, discarded otherwise.
inline ProcessResult RunBinary(const std::string& args, bool merge_stderr = false) {
  std::string command = "'";
  command += ADAPTUNE_CLI_PATH;
  command += "' " + args + (merge_stderr ? " 2>&1" : " 2>/dev/null");
  return RunShell(command);
}

}  // namespace adaptune::test
