#pragma once
#include <string>

namespace stereoped::io {

// True when `word` is exactly one finite number (nothing after it, not NaN or Inf); the
// calibration readers call everything else "not a finite number", naming file and field.
bool ParseFiniteNumber(const std::string& word, double* value);

}  // namespace stereoped::io
