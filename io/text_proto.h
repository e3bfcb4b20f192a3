#pragma once
// A reader for the protobuf text format as used by calibration files: nested `name { ... }`
// blocks and `key: value` fields, with # comments. No schema: fields are looked up by path.

#include <map>
#include <string>

namespace stereoped::io {

class TextProto {
 public:
  // Parses `text`; throws std::invalid_argument naming `source` and the line of a syntax error.
  TextProto(const std::string& text, const std::string& source);

  bool Has(const std::string& path) const { return fields_.count(path) > 0; }
  // The number at a dotted path ("left_camera.internal_parameters.k11"); throws naming the
  // file and the field when it is missing or not a finite number.
  double Number(const std::string& path) const;

 private:
  std::string source_;
  std::map<std::string, std::string> fields_;  // dotted path -> raw value
  std::map<std::string, int> lines_;           // dotted path -> line number
};

}  // namespace stereoped::io
