#include "io/template_bank_io.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <yaml-cpp/yaml.h>

#include "io/rig_io.h"

namespace stereoped::io {
using namespace stereoped::calib;  // NOLINT(google-build-using-namespace)
using namespace stereoped::detector;  // NOLINT(google-build-using-namespace)

std::string TemplateBankText(const TemplateBank& bank) {
  cv::FileStorage fs(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY |
                                  cv::FileStorage::BASE64);
  fs.writeComment("stereoped depth template bank");
  fs << "stereoped_template_bank" << TemplateBank::kFormatVersion;
  fs << "kind" << TemplateKindName(bank.kind);
  fs << "template_size" << bank.template_size();
  fs << "full_body_aspect" << bank.full_body_aspect;
  fs << "calibration" << "{" << "bias" << bank.calibration.bias << "slope" << bank.calibration.slope
     << "fitted" << static_cast<int>(bank.calibration.fitted) << "}";
  fs << "range_edges_m" << "[";
  for (double e : bank.range_edges_m) fs << (std::isfinite(e) ? e : -1.0);  // -1 = +inf
  fs << "]";
  fs << "silhouette_scores" << "[";
  for (const auto& [k, s] : bank.silhouette_scores) fs << "{" << "k" << k << "score" << s << "}";
  fs << "]";
  fs << "templates" << "[";
  for (const DepthTemplate& t : bank.templates) {
    fs << "{" << "label" << t.label << "samples" << t.samples << "mean" << t.mean;
    fs << "has_weight" << static_cast<int>(!t.weight.empty());
    if (!t.weight.empty()) fs << "weight" << t.weight;
    fs << "}";
  }
  fs << "]";
  // One string per line: FileStorage refuses strings beyond a few kilobytes.
  fs << "training_config" << "[";
  std::istringstream lines(bank.training_config);
  for (std::string line; std::getline(lines, line);) fs << line;
  fs << "]";
  return fs.releaseAndGetString();
}

namespace {

cv::FileNode Required(const cv::FileNode& node, const std::string& source,
                      const std::string& key) {
  cv::FileNode result = node[key];
  if (result.empty() || result.isNone()) {
    throw std::invalid_argument(source + ": template bank has no field '" + key + "'");
  }
  return result;
}

// Reads a template matrix after checking its declared shape, so that a corrupt rows/cols fails
// here instead of making OpenCV allocate gigabytes.
void ReadTemplateMatrix(const cv::FileNode& node, int size, const std::string& source,
                        const std::string& what, cv::Mat* out) {
  if (!node.isMap() || !node["rows"].isInt() || !node["cols"].isInt()) {
    throw std::invalid_argument(source + ": " + what + " is not an OpenCV matrix");
  }
  const int rows = static_cast<int>(node["rows"]), cols = static_cast<int>(node["cols"]);
  if (rows != size || cols != size) {
    throw std::invalid_argument(source + ": " + what + " is " + std::to_string(cols) + "x" +
                                std::to_string(rows) + ", expected " + std::to_string(size) + "x" +
                                std::to_string(size));
  }
  node >> *out;
}

// OpenCV 4.6's base64 reader can loop forever on a corrupt !!binary block (found by fuzzing), so
// the blocks' lines are checked to hold base64 characters only before OpenCV sees them.
void CheckBase64Block(const std::string& data, int line_no, const std::string& source) {
  // OpenCV's layout: a 24-byte header (the dt string, e.g. "1f", space padded; 32 base64
  // characters), then the values; base64 comes in groups of 4.
  static const std::string kAlphabet =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string header;
  for (size_t i = 0; i + 3 < 32 && i + 3 < data.size(); i += 4) {
    unsigned v = 0;
    for (size_t k = 0; k < 4; ++k) v = (v << 6) | static_cast<unsigned>(kAlphabet.find(data[i + k]) & 63);
    header += {static_cast<char>(v >> 16), static_cast<char>((v >> 8) & 255), static_cast<char>(v & 255)};
  }
  const size_t dt_end = header.find(' ');
  if (data.size() < 32 || data.size() % 4 != 0 || header.size() != 24 || dt_end == 0 ||
      dt_end == std::string::npos || header.find_first_not_of(' ', dt_end) != std::string::npos ||
      header.substr(0, dt_end).find_first_not_of("0123456789ucwsifdh") != std::string::npos) {
    throw std::invalid_argument(source + ":" + std::to_string(line_no) +
                                ": corrupt base64 data in a !!binary block");
  }
}

void CheckBase64Blocks(const std::string& text, const std::string& source) {
  size_t block_indent = std::string::npos;  // indentation of the current !!binary key, if any
  int line_no = 0, block_line = 0;
  std::string block;  // the current block's base64 characters
  for (size_t start = 0; start < text.size();) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(start, end - start);
    start = end + 1;
    ++line_no;
    const size_t indent = line.find_first_not_of(' ');
    if (indent == std::string::npos) continue;
    if (block_indent != std::string::npos && indent > block_indent) {
      if (line.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/= \r") !=
          std::string::npos) {
        throw std::invalid_argument(source + ":" + std::to_string(line_no) +
                                    ": corrupt base64 data in a !!binary block");
      }
      for (char c : line) {
        if (c != ' ' && c != '\r') block += c;
      }
      continue;
    }
    if (block_indent != std::string::npos) CheckBase64Block(block, block_line, source);
    block.clear();
    block_line = line_no;
    block_indent = line.find("!!binary") != std::string::npos ? indent : std::string::npos;
  }
  if (block_indent != std::string::npos) CheckBase64Block(block, block_line, source);
}

}  // namespace

TemplateBank ParseTemplateBank(const std::string& text, const std::string& source) {
  CheckBase64Blocks(text, source);
  cv::FileStorage fs;
  try {
    fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
  } catch (const cv::Exception& e) {
    throw std::invalid_argument(source + ": not a readable template bank (" + e.err + ")");
  } catch (const std::exception& e) {  // OpenCV's parser also throws std::length_error & co.
    throw std::invalid_argument(source + ": not a readable template bank (" + e.what() + ")");
  }
  if (!fs.isOpened()) throw std::invalid_argument(source + ": not a readable template bank");
  TemplateBank bank;
  try {
    const cv::FileNode root = fs.root();
    const int version = static_cast<int>(Required(root, source, "stereoped_template_bank"));
    if (version != TemplateBank::kFormatVersion) {
      throw std::invalid_argument(source + ": template bank format version " + std::to_string(version) +
                                  ", this program reads version " +
                                  std::to_string(TemplateBank::kFormatVersion));
    }
    try {
      bank.kind = TemplateKindFromName(static_cast<std::string>(Required(root, source, "kind")));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(source + ": " + e.what());
    }
    bank.full_body_aspect = static_cast<double>(Required(root, source, "full_body_aspect"));
    const cv::FileNode cal = Required(root, source, "calibration");
    bank.calibration.bias = static_cast<double>(cal["bias"]);
    bank.calibration.slope = static_cast<double>(cal["slope"]);
    bank.calibration.fitted = static_cast<int>(cal["fitted"]) != 0;
    for (const cv::FileNode& e : root["range_edges_m"]) {
      const double v = static_cast<double>(e);
      bank.range_edges_m.push_back(v < 0 ? std::numeric_limits<double>::infinity() : v);
    }
    for (const cv::FileNode& s : root["silhouette_scores"]) {
      bank.silhouette_scores.emplace_back(static_cast<int>(s["k"]), static_cast<double>(s["score"]));
    }
    const int size = static_cast<int>(Required(root, source, "template_size"));
    for (const cv::FileNode& t : Required(root, source, "templates")) {
      DepthTemplate dt;
      dt.label = static_cast<std::string>(t["label"]);
      dt.samples = static_cast<int>(t["samples"]);
      ReadTemplateMatrix(t["mean"], size, source, "template '" + dt.label + "' mean", &dt.mean);
      if (static_cast<int>(t["has_weight"]) != 0) {
        ReadTemplateMatrix(t["weight"], size, source, "template '" + dt.label + "' weight", &dt.weight);
      }
      if (dt.mean.rows != size || dt.mean.cols != size) {
        throw std::invalid_argument(source + ": template '" + dt.label + "' is " +
                                    std::to_string(dt.mean.cols) + "x" + std::to_string(dt.mean.rows) +
                                    ", expected " + std::to_string(size) + "x" + std::to_string(size));
      }
      bank.templates.push_back(dt);
    }
    const cv::FileNode config = root["training_config"];
    if (config.isSeq()) {
      for (const cv::FileNode& line : config) {
        bank.training_config += (bank.training_config.empty() ? "" : "\n") + static_cast<std::string>(line);
      }
    } else if (config.isString()) {
      bank.training_config = static_cast<std::string>(config);
    }
  } catch (const cv::Exception& e) {
    throw std::invalid_argument(source + ": malformed template bank (" + e.err + ")");
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::exception& e) {
    throw std::invalid_argument(source + ": malformed template bank (" + e.what() + ")");
  }
  bank.Check(source);
  return bank;
}

TemplateBank ReadTemplateBank(const std::string& path) {
  return ParseTemplateBank(io::ReadTextFile(path), path);
}

TemplateBank ReadPredecessorTemplate(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::Load(io::ReadTextFile(path));
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(path + ": not valid YAML (" + e.msg + ")");
  }
  const YAML::Node node = root["upper_body_detector"];
  if (!node || !node["x_size"] || !node["y_size"] || !node["upper_body_template"]) {
    throw std::invalid_argument(path + ": expected upper_body_detector: {x_size, y_size, "
                                "upper_body_template}");
  }
  int w = 0, h = 0;
  try {
    w = node["x_size"].as<int>();
    h = node["y_size"].as<int>();
  } catch (const YAML::Exception&) {
    throw std::invalid_argument(path + ": x_size and y_size must be integers");
  }
  const YAML::Node values = node["upper_body_template"];
  // 64-bit: x_size * y_size of a hostile file overflows int.
  const long long cells = static_cast<long long>(w) * h;
  if (w <= 0 || w != h || !values.IsSequence() || values.size() != static_cast<size_t>(cells)) {
    throw std::invalid_argument(path + ": upper_body_template must hold x_size * y_size = " +
                                std::to_string(cells) + " numbers of a square template, has " +
                                std::to_string(values.IsSequence() ? values.size() : 0));
  }
  DepthTemplate t;
  t.mean.create(h, w, CV_32F);
  try {
    for (int i = 0; i < w * h; ++i) t.mean.at<float>(i / w, i % w) = values[i].as<float>();
  } catch (const YAML::Exception&) {
    throw std::invalid_argument(path + ": upper_body_template has a value that is not a number");
  }
  t.label = "predecessor (RWTH upper_body_template.yaml)";
  TemplateBank bank;
  bank.kind = TemplateKind::kSingle;
  bank.templates.push_back(t);
  bank.training_config = "read from " + path;
  bank.Check(path);
  return bank;
}

TemplateBank ReadAnyTemplateBank(const std::string& path) {
  const std::string text = io::ReadTextFile(path);
  if (text.find("stereoped_template_bank") != std::string::npos) return ParseTemplateBank(text, path);
  if (text.find("upper_body_template") != std::string::npos) return ReadPredecessorTemplate(path);
  throw std::invalid_argument(path + ": neither a stereoped template bank nor an RWTH "
                              "upper_body_template.yaml");
}

}  // namespace stereoped::io
