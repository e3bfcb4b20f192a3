#include "detector/template_bank_io.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <opencv2/core.hpp>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "common/text_file.h"
#include "common/yaml_text.h"

namespace stereoped::detector {

namespace {

// Template matrices are stored as OpenCV stores a CV_32F matrix in base64 (so OpenCV's
// FileStorage still reads the file): !!opencv-matrix {rows, cols, dt: f, data: !!binary}, the
// binary holding a 24-byte header (the dt string "1f", space padded) and the little-endian
// floats row by row. Written and read with yaml-cpp; OpenCV's base64 reader hangs on some corrupt
// blocks (found by the fuzzer) and is not used on these files.
constexpr size_t kBinaryHeaderBytes = 24;

void EmitMatrix(YAML::Emitter* out, const cv::Mat& m) {
  CV_Assert(m.type() == CV_32F && m.isContinuous());
  std::vector<unsigned char> bytes(kBinaryHeaderBytes, ' ');
  bytes[0] = '1';
  bytes[1] = 'f';
  const auto* data = m.ptr<unsigned char>();
  bytes.insert(bytes.end(), data, data + m.total() * sizeof(float));
  *out << YAML::SecondaryTag("opencv-matrix") << YAML::BeginMap;
  *out << YAML::Key << "rows" << YAML::Value << m.rows;
  *out << YAML::Key << "cols" << YAML::Value << m.cols;
  *out << YAML::Key << "dt" << YAML::Value << "f";
  *out << YAML::Key << "data" << YAML::Value << YAML::Binary(bytes.data(), bytes.size());
  *out << YAML::EndMap;
}

// Checks the declared shape before decoding, so that a corrupt rows/cols fails here instead of
// allocating gigabytes.
cv::Mat ReadMatrix(const YAML::Node& node, int size, const std::string& source,
                   const std::string& what) {
  if (!node.IsMap() || !node["rows"] || !node["cols"] || !node["data"]) {
    throw std::invalid_argument(source + ": " + what + " is not an OpenCV matrix");
  }
  const int rows = common::ScalarField<int>(node["rows"], source, what + " rows");
  const int cols = common::ScalarField<int>(node["cols"], source, what + " cols");
  if (rows != size || cols != size) {
    throw std::invalid_argument(source + ": " + what + " is " + std::to_string(cols) + "x" +
                                std::to_string(rows) + ", expected " + std::to_string(size) + "x" +
                                std::to_string(size));
  }
  if (node["dt"] && common::ScalarField<std::string>(node["dt"], source, what + " dt") != "f") {
    throw std::invalid_argument(source + ": " + what + " must hold 32-bit floats (dt: f)");
  }
  // yaml-cpp 0.7's base64 decoder indexes its table with a plain (signed) char: a byte >= 0x80
  // reads out of bounds (found by the findings test). The alphabet is checked first.
  const YAML::Node data = node["data"];
  if (!data.IsScalar() ||
      data.Scalar().find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                      "0123456789+/= \t\r\n") != std::string::npos) {
    throw std::invalid_argument(source + ": " + what + ": data is not base64 binary");
  }
  YAML::Binary binary;
  if (!YAML::convert<YAML::Binary>::decode(data, binary)) {
    throw std::invalid_argument(source + ": " + what + ": data is not base64 binary");
  }
  const size_t expected = kBinaryHeaderBytes + static_cast<size_t>(size) * size * sizeof(float);
  // YAML::Binary::data() indexes element 0, undefined on an empty block (found by the fuzzer):
  // the size is checked first.
  const std::string header =
      binary.size() == expected
          ? std::string(reinterpret_cast<const char*>(binary.data()), kBinaryHeaderBytes)
          : std::string();
  if (binary.size() != expected || header.compare(0, 2, "1f") != 0 ||
      header.find_first_not_of(' ', 2) != std::string::npos) {
    throw std::invalid_argument(source + ": " + what + ": binary data holds " +
                                std::to_string(binary.size()) + " bytes, expected " +
                                std::to_string(expected) + " (a \"1f\" header and " +
                                std::to_string(size * size) + " floats)");
  }
  cv::Mat m(size, size, CV_32F);
  std::memcpy(m.data, binary.data() + kBinaryHeaderBytes, m.total() * sizeof(float));
  if (cv::checkRange(m) == false) {
    throw std::invalid_argument(source + ": " + what + " holds a NaN or infinite value");
  }
  return m;
}

}  // namespace

std::string TemplateBankText(const TemplateBank& bank) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::Comment("stereoped depth template bank") << YAML::BeginMap;
  out << YAML::Key << "stereoped_template_bank" << YAML::Value << TemplateBank::kFormatVersion;
  out << YAML::Key << "kind" << YAML::Value << TemplateKindName(bank.kind);
  out << YAML::Key << "template_size" << YAML::Value << bank.template_size();
  out << YAML::Key << "full_body_aspect" << YAML::Value << bank.full_body_aspect;
  out << YAML::Key << "calibration" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "bias" << YAML::Value << bank.calibration.bias;
  out << YAML::Key << "slope" << YAML::Value << bank.calibration.slope;
  out << YAML::Key << "fitted" << YAML::Value << static_cast<int>(bank.calibration.fitted);
  out << YAML::EndMap;
  out << YAML::Key << "range_edges_m" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (double e : bank.range_edges_m) out << (std::isfinite(e) ? e : -1.0);  // -1 = +inf
  out << YAML::EndSeq;
  out << YAML::Key << "silhouette_scores" << YAML::Value << YAML::BeginSeq;
  for (const auto& [k, score] : bank.silhouette_scores) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "k" << YAML::Value << k << YAML::Key
        << "score" << YAML::Value << score << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "templates" << YAML::Value << YAML::BeginSeq;
  for (const DepthTemplate& t : bank.templates) {
    out << YAML::BeginMap;
    out << YAML::Key << "label" << YAML::Value << t.label;
    out << YAML::Key << "samples" << YAML::Value << t.samples;
    out << YAML::Key << "mean" << YAML::Value;
    EmitMatrix(&out, t.mean);
    out << YAML::Key << "has_weight" << YAML::Value << static_cast<int>(!t.weight.empty());
    if (!t.weight.empty()) {
      out << YAML::Key << "weight" << YAML::Value;
      EmitMatrix(&out, t.weight);
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  // One string per line (as the OpenCV-written banks hold it).
  out << YAML::Key << "training_config" << YAML::Value << YAML::BeginSeq;
  std::istringstream lines(bank.training_config);
  for (std::string line; std::getline(lines, line);) out << line;
  out << YAML::EndSeq;
  out << YAML::EndMap;
  if (!out.good()) throw std::logic_error("template bank YAML: " + out.GetLastError());
  return "%YAML:1.0\n---\n" + std::string(out.c_str()) + "\n";
}

TemplateBank ParseTemplateBank(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(common::WithoutYaml10Header(text));
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(source + ": not a readable template bank (" + e.msg + ", line " +
                                std::to_string(e.mark.line + 1) + ")");
  }
  if (!root.IsMap()) throw std::invalid_argument(source + ": not a readable template bank");
  TemplateBank bank;
  try {
    const int version = common::ScalarField<int>(
        common::RequiredField(root, source, "stereoped_template_bank"), source, "version");
    if (version != TemplateBank::kFormatVersion) {
      throw std::invalid_argument(source + ": template bank format version " +
                                  std::to_string(version) + ", this program reads version " +
                                  std::to_string(TemplateBank::kFormatVersion));
    }
    try {
      bank.kind = TemplateKindFromName(common::ScalarField<std::string>(
          common::RequiredField(root, source, "kind"), source, "kind"));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(source + ": " + e.what());
    }
    bank.full_body_aspect = common::ScalarField<double>(
        common::RequiredField(root, source, "full_body_aspect"), source, "full_body_aspect");
    const YAML::Node cal = common::RequiredField(root, source, "calibration");
    bank.calibration.bias = common::ScalarField<double>(cal["bias"], source, "calibration.bias");
    bank.calibration.slope = common::ScalarField<double>(cal["slope"], source, "calibration.slope");
    bank.calibration.fitted =
        common::ScalarField<int>(cal["fitted"], source, "calibration.fitted") != 0;
    const YAML::Node edges = root["range_edges_m"];
    if (edges && edges.IsSequence()) {
      for (const YAML::Node& e : edges) {
        const double v = common::ScalarField<double>(e, source, "range_edges_m");
        bank.range_edges_m.push_back(v < 0 ? std::numeric_limits<double>::infinity() : v);
      }
    }
    const YAML::Node scores = root["silhouette_scores"];
    if (scores && scores.IsSequence()) {
      for (const YAML::Node& sc : scores) {
        bank.silhouette_scores.emplace_back(
            common::ScalarField<int>(sc["k"], source, "silhouette_scores.k"),
            common::ScalarField<double>(sc["score"], source, "silhouette_scores.score"));
      }
    }
    const int size = common::ScalarField<int>(common::RequiredField(root, source, "template_size"),
                                              source, "template_size");
    if (size < 1 || size > 1024) {
      throw std::invalid_argument(source + ": template_size " + std::to_string(size) +
                                  " outside 1..1024");
    }
    const YAML::Node templates = common::RequiredField(root, source, "templates");
    if (!templates.IsSequence()) {
      throw std::invalid_argument(source + ": templates must be a list");
    }
    for (const YAML::Node& t : templates) {
      DepthTemplate dt;
      dt.label = common::ScalarField<std::string>(t["label"], source, "template label");
      dt.samples =
          common::ScalarField<int>(t["samples"], source, "template '" + dt.label + "' samples");
      dt.mean = ReadMatrix(t["mean"], size, source, "template '" + dt.label + "' mean");
      if (t["has_weight"] && common::ScalarField<int>(t["has_weight"], source, "has_weight") != 0) {
        dt.weight = ReadMatrix(t["weight"], size, source, "template '" + dt.label + "' weight");
      }
      bank.templates.push_back(dt);
    }
    const YAML::Node config = root["training_config"];
    if (config && config.IsSequence()) {
      for (const YAML::Node& line : config) {
        bank.training_config += (bank.training_config.empty() ? "" : "\n") +
                                common::ScalarField<std::string>(line, source, "training_config");
      }
    } else if (config && config.IsScalar()) {
      bank.training_config = config.Scalar();
    }
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(source + ": malformed template bank (" + e.msg + ")");
  }
  bank.Check(source);
  return bank;
}

TemplateBank ReadTemplateBank(const std::string& path) {
  return ParseTemplateBank(common::ReadTextFile(path), path);
}

TemplateBank ReadPredecessorTemplate(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::Load(common::ReadTextFile(path));
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(path + ": not valid YAML (" + e.msg + ")");
  }
  const YAML::Node node = root["upper_body_detector"];
  if (!node || !node["x_size"] || !node["y_size"] || !node["upper_body_template"]) {
    throw std::invalid_argument(path +
                                ": expected upper_body_detector: {x_size, y_size, "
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
  const std::string text = common::ReadTextFile(path);
  if (text.find("stereoped_template_bank") != std::string::npos)
    return ParseTemplateBank(text, path);
  if (text.find("upper_body_template") != std::string::npos) return ReadPredecessorTemplate(path);
  throw std::invalid_argument(path +
                              ": neither a stereoped template bank nor an RWTH "
                              "upper_body_template.yaml");
}

}  // namespace stereoped::detector
