#pragma once
// The one options-check helper every stage's Options::Check() uses, so that every bad option
// reads the same way: "DisparityOptions::block_size_px = 4. Violated constraint: odd, in [1, 11]".

#include <string>

namespace stereoped::common {

// Throws std::invalid_argument("<options>::<field> = <value>. Violated constraint: <constraint>").
// The value is printed as the shortest form that reads back (0.5, 1e-06, 12), not as "%f".
[[noreturn]] void ThrowViolated(const std::string& options, const std::string& field, double value,
                                const std::string& constraint);
[[noreturn]] void ThrowViolated(const std::string& options, const std::string& field,
                                const std::string& value, const std::string& constraint);

}  // namespace stereoped::common
