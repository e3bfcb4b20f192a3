#pragma once
#include <string>

namespace stereoped::app {
// Logs to stderr with a short pattern; level is one of trace|debug|info|warn|error.
void SetUpLogging(const std::string& level);
}  // namespace stereoped::app
