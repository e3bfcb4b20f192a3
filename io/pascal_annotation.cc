#include "io/pascal_annotation.h"

#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace stereoped::io {

std::vector<cv::Rect2d> ParsePascalBoxes(const std::string& text, const std::string& source) {
  if (text.find("PASCAL Annotation") == std::string::npos) {
    throw std::invalid_argument(source + ": not a PASCAL annotation (no 'PASCAL Annotation' line)");
  }
  static const std::regex box_line(
      R"(Bounding box for object \d+ "[^"]*" \(Xmin, Ymin\) - \(Xmax, Ymax\) : \(\s*(-?\d+)\s*,\s*(-?\d+)\s*\) - \(\s*(-?\d+)\s*,\s*(-?\d+)\s*\))");
  std::vector<cv::Rect2d> boxes;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.rfind("Bounding box for object", 0) != 0) continue;
    std::smatch m;
    if (!std::regex_search(line, m, box_line)) {
      throw std::invalid_argument(source + ": line " + std::to_string(line_no) +
                                  ": expected 'Bounding box for object N \"label\" (Xmin, Ymin) - "
                                  "(Xmax, Ymax) : (x1, y1) - (x2, y2)'");
    }
    const double x1 = std::stod(m[1]), y1 = std::stod(m[2]), x2 = std::stod(m[3]),
                 y2 = std::stod(m[4]);
    if (x2 <= x1 || y2 <= y1) {
      throw std::invalid_argument(source + ": line " + std::to_string(line_no) +
                                  ": empty box (Xmax <= Xmin or Ymax <= Ymin)");
    }
    boxes.emplace_back(x1, y1, x2 - x1, y2 - y1);
  }
  return boxes;
}

std::vector<cv::Rect2d> ReadPascalBoxes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the PASCAL annotation");
  std::ostringstream text;
  text << in.rdbuf();
  return ParsePascalBoxes(text.str(), path);
}

}  // namespace stereoped::io
