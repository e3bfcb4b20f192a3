#pragma once
// yaml-cpp helpers shared by the readers of YAML files (template banks, OpenCV rig files): the
// YAML 1.0 directive OpenCV writes, and fields read with one wording of every error.

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace stereoped::common {

// OpenCV writes YAML 1.0 ("%YAML:1.0", which YAML 1.2 parsers reject): the directive line is
// dropped so that yaml-cpp reads the rest. Text without the directive is returned unchanged.
std::string WithoutYaml10Header(const std::string& text);

// node[key]; throws std::invalid_argument("<source>: missing field <key>") when it is absent or
// null.
YAML::Node RequiredField(const YAML::Node& node, const std::string& source, const std::string& key);

// The scalar as T (a number, or std::string); a floating-point value must be finite. Throws
// std::invalid_argument("<source>: field <what> is not a number" / "... is not a string" /
// "... has a NaN or Inf value").
template <typename T>
T ScalarField(const YAML::Node& node, const std::string& source, const std::string& what) {
  T v{};
  if (!node || !node.IsScalar() || !YAML::convert<T>::decode(node, v)) {
    throw std::invalid_argument(source + ": field " + what + " is not a " +
                                (std::is_same_v<T, std::string> ? "string" : "number"));
  }
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(v)) {
      throw std::invalid_argument(source + ": field " + what + " has a NaN or Inf value");
    }
  }
  return v;
}

}  // namespace stereoped::common
