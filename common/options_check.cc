#include "common/options_check.h"

#include <sstream>
#include <stdexcept>

namespace stereoped::common {

void ThrowViolated(const std::string& options, const std::string& field, double value,
                   const std::string& constraint) {
  std::ostringstream v;
  v << value;
  ThrowViolated(options, field, v.str(), constraint);
}

void ThrowViolated(const std::string& options, const std::string& field, const std::string& value,
                   const std::string& constraint) {
  throw std::invalid_argument(options + "::" + field + " = " + value +
                              ". Violated constraint: " + constraint);
}

}  // namespace stereoped::common
