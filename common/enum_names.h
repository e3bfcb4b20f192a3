#pragma once
// Enumerations that travel as words (config files, outputs, the command line): one table of
// (value, name) per enum, and the name and parse functions read it, so that a new enumerator is
// one line and the error lists every accepted word.
//
//   constexpr common::EnumName<SgbmMode> kSgbmModes[] = {{SgbmMode::kSgbm, "sgbm"}, ...};
//   std::string SgbmModeName(SgbmMode m) { return common::NameOf(kSgbmModes, m); }
//   SgbmMode ParseSgbmMode(const std::string& s) { return common::Parse(kSgbmModes, s, "SGBM
//   mode"); }

#include <cstddef>
#include <stdexcept>
#include <string>

namespace stereoped::common {

template <typename E>
struct EnumName {
  E value;
  const char* name;
};

// The table's name for `value`; a value missing from the table is a programming error.
template <typename E, size_t N>
std::string NameOf(const EnumName<E> (&table)[N], E value) {
  for (const EnumName<E>& e : table) {
    if (e.value == value) return e.name;
  }
  throw std::logic_error("enumerator " + std::to_string(static_cast<long>(value)) +
                         " has no name in its table");
}

// The value named `name`; throws std::invalid_argument("<what> '<name>': expected a, b or c").
template <typename E, size_t N>
E Parse(const EnumName<E> (&table)[N], const std::string& name, const std::string& what) {
  for (const EnumName<E>& e : table) {
    if (name == e.name) return e.value;
  }
  std::string expected;
  for (size_t i = 0; i < N; ++i) {
    expected += (i == 0 ? "" : i + 1 == N ? " or " : ", ") + std::string(table[i].name);
  }
  throw std::invalid_argument(what + " '" + name + "': expected " + expected);
}

}  // namespace stereoped::common
