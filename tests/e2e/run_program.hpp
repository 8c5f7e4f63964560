#pragma once
// Runs a program to completion and captures what it printed.

#include <string>
#include <vector>

namespace throng::test {

struct RunResult {
  int exit_code = -1;  // -1 when killed by a signal
  int signal = 0;
  std::string out, err;
  // Lines of stderr that start with "error:".
  int error_lines() const;
};

RunResult run_program(const std::string& program, const std::vector<std::string>& args);

}  // namespace throng::test
