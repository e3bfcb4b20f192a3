#include "io/text_proto.h"

#include <cctype>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "io/number_parsing.h"

namespace stereoped::io {
namespace {

struct Token {
  enum Kind { kWord, kColon, kOpen, kClose, kString } kind;
  std::string text;
  int line;
};

std::vector<Token> Tokenize(const std::string& text, const std::string& source) {
  std::vector<Token> tokens;
  int line = 1;
  for (size_t i = 0; i < text.size();) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (std::isspace(static_cast<unsigned char>(c)) || c == ';' || c == ',') {
      ++i;
    } else if (c == '#') {
      while (i < text.size() && text[i] != '\n') ++i;
    } else if (c == ':') {
      tokens.push_back({Token::kColon, ":", line});
      ++i;
    } else if (c == '{') {
      tokens.push_back({Token::kOpen, "{", line});
      ++i;
    } else if (c == '}') {
      tokens.push_back({Token::kClose, "}", line});
      ++i;
    } else if (c == '"' || c == '\'') {
      const size_t end = text.find(c, i + 1);
      if (end == std::string::npos) {
        throw std::invalid_argument(source + ":" + std::to_string(line) + ": unterminated string");
      }
      tokens.push_back({Token::kString, text.substr(i + 1, end - i - 1), line});
      for (size_t k = i; k < end; ++k) line += text[k] == '\n';
      i = end + 1;
    } else if (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '+' ||
               c == '.') {
      const size_t start = i;
      while (i < text.size() &&
             (std::isalnum(static_cast<unsigned char>(text[i])) || text[i] == '_' ||
              text[i] == '-' || text[i] == '+' || text[i] == '.')) {
        ++i;
      }
      tokens.push_back({Token::kWord, text.substr(start, i - start), line});
    } else {
      throw std::invalid_argument(source + ":" + std::to_string(line) + ": unexpected character '" +
                                  std::string(1, c) + "'");
    }
  }
  return tokens;
}

}  // namespace

TextProto::TextProto(const std::string& text, const std::string& source) : source_(source) {
  const std::vector<Token> tokens = Tokenize(text, source);
  std::vector<std::string> scope;
  auto prefix = [&scope]() {
    std::string p;
    for (const std::string& s : scope) p += s + ".";
    return p;
  };
  auto error = [&](int line, const std::string& what) {
    throw std::invalid_argument(source + ":" + std::to_string(line) + ": " + what);
  };
  for (size_t i = 0; i < tokens.size(); ++i) {
    const Token& t = tokens[i];
    if (t.kind == Token::kClose) {
      if (scope.empty()) error(t.line, "'}' without a matching '{'");
      scope.pop_back();
      continue;
    }
    if (t.kind != Token::kWord) error(t.line, "expected a field name, got '" + t.text + "'");
    size_t j = i + 1;
    if (j < tokens.size() && tokens[j].kind == Token::kColon) ++j;
    if (j >= tokens.size()) error(t.line, "field '" + t.text + "' has no value");
    if (tokens[j].kind == Token::kOpen) {
      scope.push_back(t.text);
    } else if (tokens[j].kind == Token::kWord || tokens[j].kind == Token::kString) {
      if (tokens[j - 1].kind != Token::kColon) error(t.line, "expected ':' after " + t.text);
      fields_[prefix() + t.text] = tokens[j].text;
      lines_[prefix() + t.text] = t.line;
    } else {
      error(t.line, "field '" + t.text + "' has no value");
    }
    i = j;
  }
  if (!scope.empty()) {
    throw std::invalid_argument(source + ": block '" + scope.back() + "' is not closed");
  }
}

double TextProto::Number(const std::string& path) const {
  const auto it = fields_.find(path);
  if (it == fields_.end()) throw std::invalid_argument(source_ + ": missing field " + path);
  const std::string& raw = it->second;
  double value = 0.0;
  if (!ParseFiniteNumber(raw, &value)) {
    throw std::invalid_argument(source_ + ":" + std::to_string(lines_.at(path)) + ": field " +
                                path + " = '" + raw + "' is not a finite number");
  }
  return value;
}

}  // namespace stereoped::io
