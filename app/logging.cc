#include "app/logging.h"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

namespace stereoped::app {

void SetUpLogging(const std::string& level) {
  static const auto logger = [] {
    auto l = spdlog::stderr_color_mt("stereoped");
    l->set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
    return l;
  }();
  spdlog::set_default_logger(logger);
  spdlog::set_level(spdlog::level::from_str(level));
}

}  // namespace stereoped::app
