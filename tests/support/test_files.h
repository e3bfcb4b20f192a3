#pragma once
// Files the tests read back: whole text, folder listings, line counts, and the shared data's
// Bahnhof names that most data tests use.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace stereoped::testing {

// Relative to the data root (DataPath).
inline constexpr const char* kBahnhofPairs = "eth_bahnhof/stereo_pairs";
inline constexpr const char* kBahnhofCalib =
    "eth_bahnhof/calibration/stereo_calibration_bahnhof.proto.txt";
inline constexpr const char* kBahnhofAnnotations = "eth_bahnhof/annotations/bahnhof-annot.idl";

// image_<index, 8 digits>_<camera>.<ext>: an ETH sequence's frame file name.
std::string EthFrameName(int index, int camera, const char* ext = "png");

// The whole file ("" when it cannot be read).
std::string ReadText(const std::string& path);
// The file's lines, without their newlines.
std::vector<std::string> ReadLines(const std::string& path);
// How many lines of the file are not empty.
int NonEmptyLineCount(const std::string& path);
// The names (not paths) of the folder's entries, unsorted; none when it cannot be listed.
std::vector<std::string> FileNames(const std::string& dir);
bool Contains(const std::string& text, const std::string& part);
// Writes `image` as a PNG, or as a JPEG (quality 95) when `path` ends in .jpg or .jpeg, with
// io/image_codec.h; throws std::runtime_error naming the path when it cannot.
void WriteImage(const std::string& path, const cv::Mat& image);

}  // namespace stereoped::testing
