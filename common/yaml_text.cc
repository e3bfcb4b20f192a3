#include "common/yaml_text.h"

namespace stereoped::common {

std::string WithoutYaml10Header(const std::string& text) {
  size_t i = 0;
  while (i < text.size() && (text[i] == ' ' || text[i] == '\n' || text[i] == '\r')) ++i;
  if (text.compare(i, 6, "%YAML:") == 0 || text.compare(i, 6, "%YAML ") == 0) {
    const size_t eol = text.find('\n', i);
    return eol == std::string::npos ? std::string() : text.substr(eol + 1);
  }
  return text;
}

YAML::Node RequiredField(const YAML::Node& node, const std::string& source,
                         const std::string& key) {
  YAML::Node result = node[key];
  if (!result || result.IsNull()) throw std::invalid_argument(source + ": missing field " + key);
  return result;
}

}  // namespace stereoped::common
