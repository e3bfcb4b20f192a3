// Writes the generated part of the fuzz seed corpus with the project's own writers (small
// synthetic values, nothing from the shared data):
//   fuzz_seed_writer tests/fuzz/corpus
// The hand-written seeds beside them are committed as they are.
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "detector/template_bank_io.h"
#include "io/rig_io.h"
#include "tests/verifier/tiny_network.h"
#include "verifier/jointdeep_weights.h"
#include "verifier/jointdeep_weights_io.h"

namespace {
using namespace stereoped;

void Write(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out) throw std::runtime_error(path + ": cannot be written");
  std::cout << path << " (" << text.size() << " bytes)\n";
}

detector::DepthTemplate Template(int size, float level, bool weighted) {
  detector::DepthTemplate t;
  t.mean = cv::Mat(size, size, CV_32F, cv::Scalar(0));
  cv::circle(t.mean, {size / 2, size / 3}, size / 4, cv::Scalar(level), -1);
  cv::rectangle(t.mean, {size / 4, size / 2}, {3 * size / 4, size - 1}, cv::Scalar(level), -1);
  if (weighted) t.weight = cv::Mat(size, size, CV_32F, cv::Scalar(0.5));
  t.samples = 3;
  t.label = "synthetic";
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: fuzz_seed_writer CORPUS_DIR\n";
    return 2;
  }
  const std::string dir = argv[1];

  calib::StereoRig rig;
  rig.image_size = {64, 48};
  rig.left.K = cv::Matx33d(50, 0, 32, 0, 50, 24, 0, 0, 1);
  rig.right.K = rig.left.K;
  rig.left.D = (cv::Mat_<double>(1, 5) << -0.1, 0.01, 0.001, -0.001, 0.0);
  rig.t = cv::Vec3d(-0.4, 0.001, 0.002);
  Write(dir + "/opencv_yaml_rig/generated.yaml", io::OpenCvYamlRigText(rig));

  detector::TemplateBank single;
  single.templates = {Template(8, 1.0f, false)};
  single.training_config = "fuzz seed";
  Write(dir + "/template_bank/single.yaml", detector::TemplateBankText(single));
  detector::TemplateBank weighted = single;
  weighted.kind = detector::TemplateKind::kWeighted;
  weighted.templates = {Template(8, 1.0f, true)};
  Write(dir + "/template_bank/weighted.yaml", detector::TemplateBankText(weighted));
  detector::TemplateBank distance = single;
  distance.kind = detector::TemplateKind::kDistance;
  distance.templates = {Template(8, 1.0f, false), Template(8, 0.9f, false)};
  distance.range_edges_m = {0.0, 4.0, std::numeric_limits<double>::infinity()};
  Write(dir + "/template_bank/distance.yaml", detector::TemplateBankText(distance));
  detector::TemplateBank orientation = distance;
  orientation.kind = detector::TemplateKind::kOrientation;
  orientation.range_edges_m.clear();
  orientation.silhouette_scores = {{2, 0.4}, {3, 0.35}};
  Write(dir + "/template_bank/orientation.yaml", detector::TemplateBankText(orientation));

  verifier::JointDeepWeights w;
  w.arch = verifier::testing::TinyArchitecture();
  w.input.rows = w.arch.input_rows;
  w.input.cols = w.arch.input_cols;
  w.params = verifier::InitialParams(w.arch, 7);
  w.training["epochs"] = "9";
  Write(dir + "/jointdeep_weights/tiny.txt", verifier::JointDeepWeightsText(w));
  return 0;
}
