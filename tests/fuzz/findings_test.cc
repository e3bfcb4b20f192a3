// One named regression test per bug the fuzzers found (tests/fuzz/*_fuzzer.cc); the inputs that
// found them are also in the corpus the replay tests run.
#include <gtest/gtest.h>

#include <string>

#include "common/text_file.h"
#include "detector/template_bank_io.h"
#include "io/idl.h"
#include "io/rig_io.h"
#include "tests/support/test_data.h"

namespace stereoped {
namespace {
using stereoped::testing::MakeTempDir;
using stereoped::testing::WriteText;

// The error message of `read(path)` on a file holding `text`; fails when nothing is thrown or
// when the exception is not std::invalid_argument naming the file.
template <typename Read>
std::string ErrorOf(const std::string& name, const std::string& text, Read read) {
  const std::string path = MakeTempDir("finding") + "/" + name;
  WriteText(path, text);
  try {
    read(path);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no std::invalid_argument for " << text;
  return "";
}

std::string SmallBankText() {
  detector::TemplateBank bank;
  bank.kind = detector::TemplateKind::kWeighted;
  detector::DepthTemplate t;
  t.mean = cv::Mat(8, 8, CV_32F, cv::Scalar(1.0));
  t.weight = cv::Mat(8, 8, CV_32F, cv::Scalar(0.5));
  t.label = "all";
  bank.templates = {t};
  return detector::TemplateBankText(bank);
}

// predecessor_template: x_size * y_size overflowed int (UBSan: signed integer overflow).
TEST(FuzzFindings, HugePredecessorSizeIsAnErrorNotAnOverflow) {
  const std::string msg =
      ErrorOf("upper_body_template.yaml",
              "upper_body_detector: {x_size: 65536, y_size: 65536, upper_body_template: [1]}",
              [](const std::string& p) { detector::ReadPredecessorTemplate(p); });
  EXPECT_NE(msg.find("x_size * y_size = 4294967296 numbers"), std::string::npos) << msg;
}

// idl: an image name with more digits than an int holds threw std::out_of_range from stoi.
TEST(FuzzFindings, FrameIndexTooLargeForAnIntIsNotAnEthFrame) {
  EXPECT_EQ(io::FrameIndexFromName("left/image_99999999999_0.png"), -1);
  EXPECT_EQ(io::FrameIndexFromName("left/image_2147483647_0.png"), 2147483647);
}

// template_bank: a stray ':' in a matrix made OpenCV's parser throw std::length_error, which
// escaped as an uncaught exception (std::terminate) instead of a named error. Banks are read
// with yaml-cpp since; its parse errors are named with the line.
TEST(FuzzFindings, TemplateBankParserErrorsAreNamed) {
  std::string text = SmallBankText();
  const size_t at = text.find("rows: 8");
  ASSERT_NE(at, std::string::npos) << text;
  text.replace(at, 7, "rows: [8");
  const std::string msg =
      ErrorOf("bank.yaml", text, [](const std::string& p) { detector::ReadTemplateBank(p); });
  EXPECT_NE(msg.find("not a readable template bank"), std::string::npos) << msg;
  EXPECT_NE(msg.find("line "), std::string::npos) << msg;
}

// template_bank and opencv_yaml_rig: a corrupt rows/cols made OpenCV allocate tens of GB
// (ASan: out of memory) before any shape check.
TEST(FuzzFindings, HugeDeclaredMatricesAreRejectedBeforeAllocation) {
  std::string bank = SmallBankText();
  const size_t rows = bank.find("rows: 8");
  ASSERT_NE(rows, std::string::npos);
  bank.replace(rows, 7, "rows: 2000000000");
  std::string msg =
      ErrorOf("bank.yaml", bank, [](const std::string& p) { detector::ReadTemplateBank(p); });
  EXPECT_NE(msg.find("mean is 8x2000000000, expected 8x8"), std::string::npos) << msg;

  calib::StereoRig rig;
  rig.image_size = {64, 48};
  rig.left.K = rig.right.K = cv::Matx33d(50, 0, 32, 0, 50, 24, 0, 0, 1);
  rig.t = cv::Vec3d(-0.4, 0, 0);
  std::string yaml = io::OpenCvYamlRigText(rig);
  const size_t k2 = yaml.find("rows: 3", yaml.find("K2"));
  ASSERT_NE(k2, std::string::npos) << yaml;
  yaml.replace(k2, 7, "rows: 2000000000");
  msg = ErrorOf("rig.yaml", yaml, [](const std::string& p) { io::ReadOpenCvYamlRig(p); });
  EXPECT_NE(msg.find("field K2: rows and cols must be integers in 1..16"), std::string::npos)
      << msg;
}

// template_bank: OpenCV 4.6's base64 reader looped forever on a corrupt !!binary block (the
// inputs are corpus/template_bank/timeout-*.yaml); banks are read with yaml-cpp since.
TEST(FuzzFindings, CorruptBase64InATemplateBankIsNamed) {
  std::string text = SmallBankText();
  const size_t block = text.find("!!binary");
  ASSERT_NE(block, std::string::npos) << text;
  const size_t data = text.find_first_of("\"|", block) + 2;
  text.insert(text.find_first_not_of(" \n", data) + 4, "\xff%");
  std::string msg =
      ErrorOf("bank.yaml", text, [](const std::string& p) { detector::ReadTemplateBank(p); });
  EXPECT_NE(msg.find("mean: data is not base64 binary"), std::string::npos) << msg;
  EXPECT_NO_THROW(detector::ParseTemplateBank(SmallBankText(), "good"));
  // The OpenCV-written corpus inputs that hung FileStorage fail with a message, at once.
  for (const char* name : {"timeout-base64.yaml", "timeout-base64-header.yaml"}) {
    const std::string path = std::string(STEREOPED_FUZZ_CORPUS_DIR) + "/template_bank/" + name;
    msg = ErrorOf(name, common::ReadTextFile(path),
                  [](const std::string& p) { detector::ReadTemplateBank(p); });
    EXPECT_NE(msg.find(name), std::string::npos) << msg;
  }
}

// opencv_yaml_rig: a document that is not a mapping made fs[key] assert (cv::Exception escaped).
TEST(FuzzFindings, YamlRigThatIsNotAMappingIsNamed) {
  for (const char* text : {"%YAML:1.0\n---\n- 1\n- 2\n", "%YAML:1.0\n---\nplain text\n"}) {
    const std::string msg =
        ErrorOf("rig.yaml", text, [](const std::string& p) { io::ReadOpenCvYamlRig(p); });
    EXPECT_NE(msg.find("not"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace stereoped
