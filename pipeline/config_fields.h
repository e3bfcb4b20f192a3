#pragma once
// One list of (section, key, field) bindings serves loading, validating and saving a config,
// so a new option is added in exactly one place.

#include <functional>
#include <string>
#include <variant>
#include <vector>

namespace stereoped::pipeline {

// An enum option, read and written by name: parsed once when the config is loaded, so stages
// compare enums, never strings. `set` throws std::invalid_argument naming the accepted names.
struct EnumField {
  std::function<std::string()> get;
  std::function<void(const std::string&)> set;
};

template <typename E>
EnumField BindEnum(E* field, std::string (*name)(E), E (*parse)(const std::string&)) {
  return {[field, name] { return name(*field); },
          [field, parse](const std::string& value) { *field = parse(value); }};
}

// A number that may also be `auto`, stored as 0 (the options' own convention for automatic).
// Reads `auto`, or a number (0 = auto as well); writes `auto` for 0.
EnumField BindAuto(double* field);
EnumField BindAuto(int* field);

struct ConfigField {
  std::string section;
  std::string key;
  std::variant<int*, double*, bool*, std::string*, std::vector<double>*, EnumField> target;
  std::string help;  // unit and meaning, written as a comment into config.yaml
  // A key of an earlier version, still read (so that old config.yaml and run.json files load)
  // but never written.
  bool retired = false;
};

using ConfigFields = std::vector<ConfigField>;

// Applies the YAML text to the bound fields. Throws std::invalid_argument naming `source`, the
// field (section.key) and the expected form for unknown fields, wrong types or bad YAML.
void ApplyYaml(const std::string& yaml_text, const std::string& source, const ConfigFields& fields);

// The bound fields' current values as YAML, one mapping per section, with help comments.
std::string FieldsToYaml(const ConfigFields& fields);
// Whether the YAML text gives section.key a value (false for text that does not parse).
bool YamlSetsField(const std::string& yaml_text, const std::string& section,
                   const std::string& key);

}  // namespace stereoped::pipeline
