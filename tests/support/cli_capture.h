#pragma once
// Runs one subcommand's entry point in-process, as `stereoped <name> <args...>` would, with its
// stdout and stderr (the spdlog log) captured.

#include <string>
#include <vector>

namespace stereoped::testing {

struct CliOutcome {
  int code = 0;
  std::string out;  // stdout: summaries, tables
  std::string log;  // stderr: spdlog
};

using CommandEntry = int (*)(int argc, char** argv);

CliOutcome RunCaptured(CommandEntry command, const std::string& name,
                       std::vector<std::string> args);

}  // namespace stereoped::testing
