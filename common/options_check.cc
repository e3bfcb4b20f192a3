#include "common/options_check.h"

#include <charconv>
#include <stdexcept>

namespace stereoped::common {

void ThrowViolated(const std::string& options, const std::string& field, double value,
                   const std::string& constraint) {
  // The shortest form that reads back as the same double: 1.0000001 stays 1.0000001.
  char text[64];
  const std::to_chars_result r = std::to_chars(text, text + sizeof(text), value);
  ThrowViolated(options, field, std::string(text, r.ptr), constraint);
}

void ThrowViolated(const std::string& options, const std::string& field, const std::string& value,
                   const std::string& constraint) {
  throw std::invalid_argument(options + "::" + field + " = " + value +
                              ". Violated constraint: " + constraint);
}

}  // namespace stereoped::common
