// GridComponents against the OpenCV call it replaces: the same labels, numbered alike, and the
// same areas, on random grids from sparse to dense, of odd and even sizes, with OpenCV's serial
// and parallel labelling.

#include "common/grid_components.h"

#include <gtest/gtest.h>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace stereoped::common {
namespace {

void ExpectSameAsOpenCv(const cv::Mat& grid, GridComponents* ours, const std::string& what) {
  cv::Mat labels, stats, centroids;
  const int expected = cv::connectedComponentsWithStats(grid, labels, stats, centroids, 8, CV_32S);
  const int count = ours->Label(grid);
  ASSERT_EQ(count, expected) << what;
  ASSERT_EQ(ours->labels().size(), grid.size()) << what;
  ASSERT_TRUE(ours->labels().isContinuous()) << what;  // the ROI extractor indexes it by cell
  ASSERT_EQ(cv::countNonZero(ours->labels() != labels), 0) << what;
  for (int c = 1; c < count; ++c) {
    ASSERT_EQ(ours->area(c), stats.at<int>(c, cv::CC_STAT_AREA)) << what << " label " << c;
  }
}

TEST(GridComponents, SameLabelsInTheSameOrderAsOpenCv) {
  const int threads = cv::getNumThreads();
  cv::RNG rng(7);
  GridComponents ours;  // one object throughout: its buffers are reused
  for (const int opencv_threads : {1, 2}) {
    cv::setNumThreads(opencv_threads);
    for (const cv::Size size :
         {cv::Size(400, 400), cv::Size(37, 51), cv::Size(64, 3), cv::Size(1, 30), cv::Size(30, 1),
          cv::Size(1, 1), cv::Size(2, 2), cv::Size(9, 10)}) {
      for (const double density : {0.0, 0.02, 0.1, 0.3, 0.5, 0.7, 1.0}) {
        cv::Mat noise(size, CV_32FC1), grid;
        rng.fill(noise, cv::RNG::UNIFORM, 0.0, 1.0);
        grid = noise < density;  // 255 where occupied
        ExpectSameAsOpenCv(grid, &ours,
                           "threads " + std::to_string(opencv_threads) + " size " +
                               std::to_string(size.width) + "x" + std::to_string(size.height) +
                               " density " + std::to_string(density));
        // Blobs, as the blurred histogram gives: components that reach into each other's
        // first rows and wrap around one another.
        cv::Mat blobs = cv::Mat::zeros(size, CV_8UC1);
        for (int i = 0; i < 12; ++i) {
          const cv::Point centre(rng.uniform(0, size.width), rng.uniform(0, size.height));
          if (i % 3 == 0) {
            cv::ellipse(blobs, centre, cv::Size(rng.uniform(2, 20), rng.uniform(2, 20)),
                        rng.uniform(0, 180), 0, rng.uniform(90, 300), cv::Scalar(1), 1);
          } else {
            cv::circle(blobs, centre, rng.uniform(0, 8), cv::Scalar(1), cv::FILLED);
          }
        }
        ExpectSameAsOpenCv(blobs, &ours,
                           "blobs, threads " + std::to_string(opencv_threads) + " size " +
                               std::to_string(size.width) + "x" + std::to_string(size.height));
      }
    }
  }
  cv::setNumThreads(threads);
}

TEST(GridComponents, RejectsOtherTypes) {
  GridComponents ours;
  EXPECT_THROW(ours.Label(cv::Mat(3, 3, CV_32F)), std::invalid_argument);
  EXPECT_THROW(ours.Label(cv::Mat()), std::invalid_argument);
}

}  // namespace
}  // namespace stereoped::common
