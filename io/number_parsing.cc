#include "io/number_parsing.h"

#include <cmath>
#include <stdexcept>

namespace stereoped::io {

bool ParseFiniteNumber(const std::string& word, double* value) {
  size_t used = 0;
  try {
    *value = std::stod(word, &used);
  } catch (const std::exception&) {
    return false;
  }
  return used == word.size() && std::isfinite(*value);
}

}  // namespace stereoped::io
