// common/opencv_extras.h without its module: ctest runs this with STEREOPED_MODULE_DIR pointing
// at a folder that does not exist, so every call must fail with the one message that says what
// needed the module and where it was looked for. (With the module, the video sources and the
// `wls` hole filling are tested in tests/io/frame_source_test.cc and tests/stereo/.)

#include <gtest/gtest.h>

#include <cstdlib>
#include <stdexcept>
#include <string>

#include "common/opencv_extras.h"

namespace stereoped::common {
namespace {

std::string ErrorOf(void (*call)()) {
  try {
    call();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "no error";
}

TEST(OpencvExtrasMissing, EveryCallNamesWhatNeededItAndWhereItLooked) {
  const char* dir = std::getenv("STEREOPED_MODULE_DIR");
  ASSERT_NE(dir, nullptr) << "ctest sets STEREOPED_MODULE_DIR";
  const std::string where = "libstereoped_opencv_extras.so not found (looked in " +
                            std::string(dir) +
                            "); set STEREOPED_MODULE_DIR, or reinstall stereoped";
  EXPECT_EQ(ErrorOf([] { OpenVideoFile("/tmp/x.avi"); }), "reading a video: " + where);
  EXPECT_EQ(ErrorOf([] { OpenVideoDevice(0); }), "reading a camera: " + where);
  EXPECT_EQ(ErrorOf([] { WriteVideoFile("/tmp/x.avi", "MJPG", 10, {}); }),
            "writing a video: " + where);
  EXPECT_EQ(ErrorOf([] { RequireOpencvExtras("disparity.hole_filling: wls"); }),
            "disparity.hole_filling: wls: " + where);
  EXPECT_EQ(ErrorOf([] {
              cv::Mat out;
              FastGlobalSmootherFilter(cv::Mat(4, 4, CV_8U), cv::Mat(4, 4, CV_32F), &out, 1, 1);
            }),
            "disparity.hole_filling: wls: " + where);
}

}  // namespace
}  // namespace stereoped::common
