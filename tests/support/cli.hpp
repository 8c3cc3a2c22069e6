// The walkex CLI run from a test (WALKEX_CLI, the binary the tests were built with): its exit
// code and everything it printed (stdout and stderr together).
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace walkex::test {

struct CliRun {
  int exit_code;
  std::string out;
};

inline CliRun runCli(const std::string& args) {
  const std::string cmd = std::string(WALKEX_CLI) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int status = pclose(p);
  return {WEXITSTATUS(status), out};
}

}  // namespace walkex::test
