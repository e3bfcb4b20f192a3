#include "verifier/jointdeep_weights_io.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace stereoped::verifier {
namespace {

const char* kMagic = "stereoped-jointdeep-weights";

std::string ShapeText(const std::vector<int>& shape) {
  std::string s;
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? "x" : "") + std::to_string(shape[i]);
  return s;
}

std::vector<std::string> Split(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> tokens;
  std::string t;
  while (in >> t) tokens.push_back(t);
  return tokens;
}

class Parser {
 public:
  Parser(const std::string& text, const std::string& source) : source_(source) {
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) lines_.push_back(line);
  }

  [[noreturn]] void Fail(const std::string& what) const {
    throw std::invalid_argument(source_ + ": line " + std::to_string(line_no_) + ": " + what);
  }
  [[noreturn]] void FailFile(const std::string& what) const {
    throw std::invalid_argument(source_ + ": " + what);
  }

  // The next non-empty line's tokens; empty at the end of the text.
  std::vector<std::string> Next() {
    while (next_ < lines_.size()) {
      line_no_ = static_cast<int>(++next_);
      std::vector<std::string> tokens = Split(lines_[next_ - 1]);
      if (!tokens.empty() && tokens[0][0] != '#') return tokens;
    }
    return {};
  }
  const std::string& CurrentLine() const { return lines_[next_ - 1]; }

  int Int(const std::string& token, const char* what) const {
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(token.c_str(), &end, 10);
    if (errno != 0 || end == token.c_str() || *end != '\0' || v < -1000000 || v > 1000000) {
      Fail(std::string("expected an integer ") + what + ", got '" + token + "'");
    }
    return static_cast<int>(v);
  }
  double Double(const std::string& token, const char* what) const {
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end == token.c_str() || *end != '\0' || !std::isfinite(v)) {
      Fail(std::string("expected a finite number ") + what + ", got '" + token + "'");
    }
    return v;
  }

  // Reads `n` finite floats from the following lines into `out`.
  void Values(size_t n, const std::string& tensor, float* out) {
    size_t got = 0;
    while (got < n) {
      if (next_ >= lines_.size()) {
        FailFile("tensor " + tensor + ": file ends after " + std::to_string(got) + " of " +
                 std::to_string(n) + " values");
      }
      line_no_ = static_cast<int>(++next_);
      const char* p = lines_[next_ - 1].c_str();
      while (true) {
        while (*p == ' ' || *p == '\t' || *p == '\r') ++p;
        if (*p == '\0') break;
        char* end = nullptr;
        const float v = std::strtof(p, &end);
        if (end == p || (*end != '\0' && *end != ' ' && *end != '\t' && *end != '\r')) {
          Fail("tensor " + tensor + ": value " + std::to_string(got) + " is not a number");
        }
        if (!std::isfinite(v)) {
          Fail("tensor " + tensor + ": value " + std::to_string(got) + " is not finite");
        }
        if (got == n) {
          Fail("tensor " + tensor + ": more than the " + std::to_string(n) +
               " values of its shape");
        }
        out[got++] = v;
        p = end;
      }
    }
  }

 private:
  std::string source_;
  std::vector<std::string> lines_;
  size_t next_ = 0;
  int line_no_ = 0;
};

}  // namespace

std::string JointDeepWeightsText(const JointDeepWeights& w) {
  w.arch.Check();
  w.input.Check();
  JointDeepParams params = w.params;
  const std::vector<ParamTensor> tensors = NamedTensors(w.arch, &params);
  std::ostringstream out;
  out << kMagic << " " << kJointDeepWeightsVersion << "\n";
  out << "# jointDeep verifier weights (stereoped); channels: Y | [Y U; V 0] at half size | "
         "Sobel magnitudes [eY eU; eV max], each standardised per sample\n";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.9g", w.input.context);
  out << "input rows " << w.input.rows << "\ninput cols " << w.input.cols << "\ninput context "
      << buf << "\n";
  std::snprintf(buf, sizeof(buf), "%.9g", w.input.std_epsilon);
  out << "input std_epsilon " << buf << "\n";
  for (const auto& [key, value] : w.training) {
    if (key.empty() || key.find_first_of(" \t\n") != std::string::npos ||
        value.find('\n') != std::string::npos) {
      throw std::invalid_argument("JointDeepWeights::training key '" + key +
                                  "': keys are one word, values one line");
    }
    out << "training " << key << " " << value << "\n";
  }
  const JointDeepArchitecture& a = w.arch;
  out << "architecture input " << a.input_channels << " " << a.input_rows << " " << a.input_cols
      << "\narchitecture conv " << a.conv_maps << " " << a.kernel << "\narchitecture pool "
      << a.pool << "\narchitecture max_displacement " << a.max_displacement << "\n";
  out << "# part: level rows cols anchor_row anchor_col fixed zero_row zero_col zero_rows "
         "zero_cols\n";
  for (const PartSpec& p : a.parts) {
    out << "architecture part " << p.level << " " << p.rows << " " << p.cols << " " << p.anchor_row
        << " " << p.anchor_col << " " << (p.fixed ? 1 : 0) << " " << p.zero_row << " " << p.zero_col
        << " " << p.zero_rows << " " << p.zero_cols << "\n";
  }
  auto links = [&out](const char* name, const std::vector<std::vector<int>>& inputs) {
    for (const std::vector<int>& in : inputs) {
      out << "architecture " << name << " " << in.size();
      for (int i : in) out << " " << i;
      out << "\n";
    }
  };
  links("level2", a.level2_inputs);
  links("level3", a.level3_inputs);
  for (const ParamTensor& t : tensors) {
    out << "tensor " << t.name << " " << ShapeText(t.shape) << "\n";
    for (size_t i = 0; i < t.size; ++i) {
      std::snprintf(buf, sizeof(buf), "%.9g", t.data[i]);
      out << buf << ((i % 10 == 9 || i + 1 == t.size) ? "\n" : " ");
    }
  }
  out << "end\n";
  return out.str();
}

JointDeepWeights ParseJointDeepWeights(const std::string& text, const std::string& source) {
  Parser p(text, source);
  std::vector<std::string> t = p.Next();
  if (t.size() != 2 || t[0] != kMagic) {
    p.FailFile(std::string("not a jointDeep weights file (expected a first line '") + kMagic + " " +
               std::to_string(kJointDeepWeightsVersion) + "')");
  }
  if (p.Int(t[1], "version") != kJointDeepWeightsVersion) {
    p.Fail("weights format version " + t[1] + ", this build reads version " +
           std::to_string(kJointDeepWeightsVersion));
  }
  JointDeepWeights w;
  w.arch = JointDeepArchitecture{};
  w.arch.parts.clear();
  std::set<std::string> input_keys;
  bool have_input = false, have_conv = false, have_pool = false, have_disp = false;
  // Header: input, training and architecture lines, up to the first tensor.
  for (t = p.Next(); !t.empty() && t[0] != "tensor"; t = p.Next()) {
    const std::string& kind = t[0];
    auto need = [&](size_t n) {
      if (t.size() != n)
        p.Fail("'" + kind + " " + (t.size() > 1 ? t[1] : "") + "' needs " + std::to_string(n - 1) +
               " fields");
    };
    if (kind == "input") {
      need(3);
      if (t[1] == "rows")
        w.input.rows = p.Int(t[2], "input rows");
      else if (t[1] == "cols")
        w.input.cols = p.Int(t[2], "input cols");
      else if (t[1] == "context")
        w.input.context = p.Double(t[2], "input context");
      else if (t[1] == "std_epsilon")
        w.input.std_epsilon = p.Double(t[2], "input std_epsilon");
      else
        p.Fail("unknown input field '" + t[1] + "'");
      input_keys.insert(t[1]);
    } else if (kind == "training") {
      if (t.size() < 2) p.Fail("'training' needs a key");
      const std::string& line = p.CurrentLine();
      const size_t at = line.find(t[1], line.find("training") + 8) + t[1].size();
      std::string value = at < line.size() ? line.substr(at) : "";
      const size_t first = value.find_first_not_of(" \t");
      value = first == std::string::npos ? "" : value.substr(first);
      while (!value.empty() && (value.back() == '\r' || value.back() == ' ')) value.pop_back();
      w.training[t[1]] = value;
    } else if (kind == "architecture") {
      if (t.size() < 2) p.Fail("'architecture' needs a field");
      const std::string& f = t[1];
      if (f == "input") {
        need(5);
        w.arch.input_channels = p.Int(t[2], "channels");
        w.arch.input_rows = p.Int(t[3], "rows");
        w.arch.input_cols = p.Int(t[4], "cols");
        have_input = true;
      } else if (f == "conv") {
        need(4);
        w.arch.conv_maps = p.Int(t[2], "maps");
        w.arch.kernel = p.Int(t[3], "kernel");
        have_conv = true;
      } else if (f == "pool") {
        need(3);
        w.arch.pool = p.Int(t[2], "pool");
        have_pool = true;
      } else if (f == "max_displacement") {
        need(3);
        w.arch.max_displacement = p.Int(t[2], "max_displacement");
        have_disp = true;
      } else if (f == "part") {
        need(12);
        PartSpec s;
        s.level = p.Int(t[2], "level");
        s.rows = p.Int(t[3], "rows");
        s.cols = p.Int(t[4], "cols");
        s.anchor_row = p.Int(t[5], "anchor_row");
        s.anchor_col = p.Int(t[6], "anchor_col");
        s.fixed = p.Int(t[7], "fixed") != 0;
        s.zero_row = p.Int(t[8], "zero_row");
        s.zero_col = p.Int(t[9], "zero_col");
        s.zero_rows = p.Int(t[10], "zero_rows");
        s.zero_cols = p.Int(t[11], "zero_cols");
        w.arch.parts.push_back(s);
      } else if (f == "level2" || f == "level3") {
        if (t.size() < 3) p.Fail("'architecture " + f + "' needs a count");
        const int n = p.Int(t[2], "count");
        if (n < 0 || static_cast<int>(t.size()) != 3 + n) {
          p.Fail("'architecture " + f + "' announces " + t[2] + " inputs, the line has " +
                 std::to_string(t.size() - 3));
        }
        std::vector<int> in;
        for (int i = 0; i < n; ++i) in.push_back(p.Int(t[3 + i], "input index"));
        (f == "level2" ? w.arch.level2_inputs : w.arch.level3_inputs).push_back(in);
      } else {
        p.Fail("unknown architecture field '" + f + "'");
      }
    } else {
      p.Fail("unexpected '" + kind + "' (expected input, training, architecture or tensor)");
    }
  }
  for (const char* k : {"rows", "cols", "context", "std_epsilon"}) {
    if (!input_keys.count(k))
      p.FailFile(std::string("missing 'input ") + k + "' line (truncated?)");
  }
  if (!have_input || !have_conv || !have_pool || !have_disp) {
    p.FailFile(
        "missing an 'architecture input|conv|pool|max_displacement' line (a truncated "
        "file? it must end with the 'end' line)");
  }
  try {
    w.arch.Check();
    w.input.Check();
  } catch (const std::invalid_argument& e) {
    // A file cut short loses its last architecture lines first: say so, not only which check
    // of the shapes failed.
    p.FailFile(std::string("the architecture is incomplete or inconsistent (a truncated or "
                           "edited file?): ") +
               e.what());
  }
  if (w.arch.input_channels != 3 || w.arch.input_rows != w.input.rows ||
      w.arch.input_cols != w.input.cols) {
    p.FailFile("the architecture's input " + std::to_string(w.arch.input_channels) + "x" +
               std::to_string(w.arch.input_rows) + "x" + std::to_string(w.arch.input_cols) +
               " does not match the input window 3x" + std::to_string(w.input.rows) + "x" +
               std::to_string(w.input.cols));
  }
  // Tensors.
  w.params = ZeroParams(w.arch);
  std::vector<ParamTensor> expected = NamedTensors(w.arch, &w.params);
  std::set<std::string> seen;
  for (; !t.empty() && t[0] == "tensor"; t = p.Next()) {
    if (t.size() != 3) p.Fail("expected 'tensor <name> <shape>'");
    ParamTensor* target = nullptr;
    for (ParamTensor& e : expected) {
      if (e.name == t[1]) target = &e;
    }
    if (!target) p.Fail("unknown tensor '" + t[1] + "'");
    if (!seen.insert(t[1]).second) p.Fail("tensor '" + t[1] + "' appears twice");
    if (t[2] != ShapeText(target->shape)) {
      p.Fail("tensor " + t[1] + " has shape " + t[2] + ", the architecture needs " +
             ShapeText(target->shape));
    }
    p.Values(target->size, t[1], target->data);
  }
  for (const ParamTensor& e : expected) {
    if (!seen.count(e.name))
      p.FailFile("missing tensor '" + e.name + "' (" + ShapeText(e.shape) + ")");
  }
  if (t.empty() || t[0] != "end") {
    if (t.empty()) p.FailFile("file ends without the 'end' line (truncated?)");
    p.Fail("expected 'end' or another tensor, got '" + t[0] + "'");
  }
  if (!p.Next().empty()) p.Fail("text after 'end'");
  return w;
}

JointDeepWeights ReadJointDeepWeights(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the jointDeep weights file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw std::runtime_error(path + ": read error");
  return ParseJointDeepWeights(text.str(), path);
}

}  // namespace stereoped::verifier
