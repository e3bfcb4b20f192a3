#include "tests/support/cli_capture.h"

#include <gtest/gtest.h>

namespace stereoped::testing {

CliOutcome RunCaptured(CommandEntry command, const std::string& name,
                       std::vector<std::string> args) {
  args.insert(args.begin(), name);
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);  // argv[argc] is null, as main's is
  ::testing::internal::CaptureStderr();
  ::testing::internal::CaptureStdout();
  CliOutcome outcome;
  outcome.code = command(static_cast<int>(args.size()), argv.data());
  outcome.out = ::testing::internal::GetCapturedStdout();
  outcome.log = ::testing::internal::GetCapturedStderr();
  return outcome;
}

}  // namespace stereoped::testing
