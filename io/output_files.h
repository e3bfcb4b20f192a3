#pragma once
// Output files are written whole or not at all: to a temporary name beside the target, then
// renamed, so a crash or a full disk never leaves a half-written file under the final name.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace stereoped::io {

// Throws std::runtime_error naming the path when it cannot be written.
void WriteFileAtomically(const std::string& path, const std::string& contents);
void WritePngAtomically(const std::string& path, const cv::Mat& image);

// Creates `dir` (and parents) and checks that files can be created in it; throws naming it.
void PrepareOutputDir(const std::string& dir);

}  // namespace stereoped::io
