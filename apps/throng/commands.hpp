#pragma once
// The subcommands of the `throng` program. main.cpp parses the command line
// (CLI11 is included there only) into these plain option structs.

#include "throng/mesh/load_model.hpp"

#include <filesystem>
#include <optional>
#include <string>

namespace throng::app {

// Exit codes, documented in the README.
enum ExitCode : int {
  exit_ok = 0,
  exit_bad_input = 1,
  exit_bad_usage = 2,
  exit_not_available = 3,
  exit_internal_error = 4,
};

// Thrown by a subcommand that a later version of Throng fills in.
struct NotAvailable {
  std::string command, what;
};

struct InspectOptions {
  std::filesystem::path input;
  mesh::ImportOptions import;
  std::optional<std::filesystem::path> png;
  int png_size = 1600;
  bool json = false;
};
int run_inspect(const InspectOptions& options);

// bake, path, run, render, bench: parsed loosely until their issues land.
int run_pending(const std::string& command);

}  // namespace throng::app
