#pragma once
// ETH / Caltech .idl annotation and detection files:
//   "left/image_00000001_0.png": (212, 204, 232, 261), (223, 181, 259, 285):0.83;
// one line per frame, the last one ending in '.', boxes (x1, y1, x2, y2) in raw left-image pixels,
// corners possibly swapped (sorted on reading), an optional ":score" per box.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace stereoped::io {

struct IdlBox {
  cv::Rect2d box;      // x, y, width, height with sorted corners
  double score = 1.0;  // 1 when the file gives none
  bool has_score = false;
};

struct IdlFrame {
  std::string name;  // as in the file, e.g. "left/image_00000001_0.png"
  std::vector<IdlBox> boxes;
};

// Parses `text`; throws std::invalid_argument naming `source`, the line number and what was
// expected on a malformed line. A frame name may appear once.
std::vector<IdlFrame> ParseIdl(const std::string& text, const std::string& source);
std::vector<IdlFrame> ReadIdlFile(const std::string& path);

// One frame's line without its terminator (';' between lines, '.' after the last; a file whose
// last line ends in ';', as a streamed file cut short does, parses too).
std::string IdlLine(const IdlFrame& frame, bool with_scores);
// The .idl text of `frames`, scores written on every box when `with_scores`.
std::string IdlText(const std::vector<IdlFrame>& frames, bool with_scores);

// The frame index in an ETH image name ("left/image_00000042_0.png" -> 42), or -1.
int FrameIndexFromName(const std::string& name);

}  // namespace stereoped::io
