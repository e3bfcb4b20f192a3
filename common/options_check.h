#pragma once
// The one options-check helper every stage's Options::Check() uses, so that every bad option
// reads the same way: "DisparityOptions::block_size_px = 4. Violated constraint: odd, in [1, 11]".

#include <string>
#include <utility>

namespace stereoped::common {

// Throws std::invalid_argument("<options>::<field> = <value>. Violated constraint: <constraint>").
// The value is printed as the shortest form that reads back (0.5, 1e-06, 12), not as "%f".
[[noreturn]] void ThrowViolated(const std::string& options, const std::string& field, double value,
                                const std::string& constraint);
[[noreturn]] void ThrowViolated(const std::string& options, const std::string& field,
                                const std::string& value, const std::string& constraint);

// ThrowViolated bound to one Options struct's name, for its Check():
//   const common::Violation violated("DisparityOptions");
//   if (block_size_px % 2 == 0) violated("block_size_px", block_size_px, "odd, in [1, 11]");
class Violation {
 public:
  explicit Violation(std::string options) : options_(std::move(options)) {}
  [[noreturn]] void operator()(const std::string& field, double value,
                               const std::string& constraint) const {
    ThrowViolated(options_, field, value, constraint);
  }
  [[noreturn]] void operator()(const std::string& field, const std::string& value,
                               const std::string& constraint) const {
    ThrowViolated(options_, field, value, constraint);
  }

 private:
  std::string options_;
};

}  // namespace stereoped::common
