#pragma once
// Helpers for the YAML files OpenCV writes, read with yaml-cpp.

#include <string>

namespace stereoped::io {

// OpenCV writes YAML 1.0 ("%YAML:1.0", which YAML 1.2 parsers reject): the directive line is
// dropped so that yaml-cpp reads the rest. Text without the directive is returned unchanged.
std::string WithoutYaml10Header(const std::string& text);

}  // namespace stereoped::io
