// The grid filters against the OpenCV calls they replace, on random grids of the sizes the
// labeller and the ROI extractor use and on degenerate ones.

#include "common/grid_filters.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace stereoped::common {
namespace {

// The blur as defined, one output at a time: rows then columns, each output's taps summed
// from t = 0, OpenCV's kernel and border. GaussianBlur32F sums in this order, so it must give
// these values to the bit, whatever it skips.
cv::Mat DefinitionBlur(const cv::Mat& in, double sigma) {
  const int n = cvRound(sigma * 8 + 1) | 1, reach = n / 2;
  const cv::Mat kernel = cv::getGaussianKernel(n, sigma, CV_32F);
  const float* k = kernel.ptr<float>();
  cv::Mat rows(in.size(), CV_32FC1), out(in.size(), CV_32FC1);
  for (int r = 0; r < in.rows; ++r) {
    for (int c = 0; c < in.cols; ++c) {
      float s = 0.0f;
      for (int t = 0; t < n; ++t) {
        s += k[t] *
             in.at<float>(r, cv::borderInterpolate(c - reach + t, in.cols, cv::BORDER_REFLECT_101));
      }
      rows.at<float>(r, c) = s;
    }
  }
  for (int r = 0; r < in.rows; ++r) {
    for (int c = 0; c < in.cols; ++c) {
      float s = 0.0f;
      for (int t = 0; t < n; ++t) {
        s += k[t] * rows.at<float>(
                        cv::borderInterpolate(r - reach + t, in.rows, cv::BORDER_REFLECT_101), c);
      }
      out.at<float>(r, c) = s;
    }
  }
  return out;
}

TEST(Dilate3x3, EqualsCvDilateWithA3x3Rectangle) {
  cv::RNG rng(3);
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3));
  for (const cv::Size size : {cv::Size(160, 300), cv::Size(1, 1), cv::Size(7, 1), cv::Size(1, 9),
                              cv::Size(2, 2), cv::Size(33, 17)}) {
    cv::Mat grid(size, CV_8UC1);
    rng.fill(grid, cv::RNG::UNIFORM, 0, 2);
    grid.at<uchar>(0, 0) = 1;  // a corner, where the border matters
    cv::Mat expected, ours, row_max;
    cv::dilate(grid, expected, kernel);
    Dilate3x3(grid, &ours, &row_max);
    EXPECT_EQ(cv::countNonZero(ours != expected), 0) << size;
    // In place, as the labeller calls it.
    Dilate3x3(grid, &grid, &row_max);
    EXPECT_EQ(cv::countNonZero(grid != expected), 0) << size;
  }
  cv::Mat out, row_max;
  EXPECT_THROW(Dilate3x3(cv::Mat(3, 3, CV_32F), &out, &row_max), std::invalid_argument);
}

TEST(GaussianBlur32F, EqualsCvGaussianBlurToFloatRounding) {
  cv::RNG rng(5);
  for (const double sigma : {0.4, 1.0, 1.5, 3.0}) {
    GaussianBlur32F blur(sigma);
    EXPECT_EQ(blur.taps(), cvRound(sigma * 8 + 1) | 1) << sigma;
    for (const cv::Size size :
         {cv::Size(160, 300), cv::Size(3, 3), cv::Size(1, 12), cv::Size(12, 1), cv::Size(29, 41)}) {
      cv::Mat image(size, CV_32FC1);
      rng.fill(image, cv::RNG::UNIFORM, 0.0, 1.0);
      image.at<float>(size.height / 2, size.width / 2) = 50.0f;  // a peak, as one busy cell
      cv::Mat expected, ours;
      cv::GaussianBlur(image, expected, cv::Size(0, 0), sigma);
      blur.Apply(image, &ours);
      ASSERT_EQ(ours.size(), expected.size());
      EXPECT_EQ(cv::countNonZero(ours != DefinitionBlur(image, sigma)), 0) << sigma << " " << size;
      double worst = 0.0;
      for (int r = 0; r < size.height; ++r) {
        for (int c = 0; c < size.width; ++c) {
          const double e = expected.at<float>(r, c);
          worst = std::max(worst, std::abs(ours.at<float>(r, c) - e) / (1.0 + std::abs(e)));
        }
      }
      EXPECT_LT(worst, 1e-6) << "sigma " << sigma << " size " << size;
      blur.Apply(image, &image);  // in place
      EXPECT_EQ(cv::countNonZero(image != ours), 0) << sigma << " " << size;
    }
  }
  EXPECT_THROW(GaussianBlur32F(0.0), std::invalid_argument);
  cv::Mat out;
  EXPECT_THROW(GaussianBlur32F(1.0).Apply(cv::Mat(3, 3, CV_8U), &out), std::invalid_argument);
}

// The occupancy histograms are mostly empty, and the blur skips what only zeros reach: a few busy
// cells, near the borders too, must still spread exactly as far as OpenCV spreads them.
TEST(GaussianBlur32F, SparseGridsSpreadAsFarAsOpenCvs) {
  cv::RNG rng(11);
  for (const double sigma : {0.4, 1.5, 3.0}) {
    GaussianBlur32F blur(sigma);
    for (const cv::Size size : {cv::Size(400, 400), cv::Size(5, 40), cv::Size(40, 5)}) {
      for (int trial = 0; trial < 4; ++trial) {
        cv::Mat image = cv::Mat::zeros(size, CV_32FC1);
        for (int i = 0; i < 1 + trial * 3; ++i) {
          image.at<float>(rng.uniform(0, size.height), rng.uniform(0, size.width)) =
              static_cast<float>(rng.uniform(0.01, 5.0));
        }
        if (trial == 3) image.at<float>(size.height - 1, 0) = 1.0f;  // a corner
        cv::Mat expected, ours;
        cv::GaussianBlur(image, expected, cv::Size(0, 0), sigma);
        blur.Apply(image, &ours);
        int spread = 0;
        for (int r = 0; r < size.height; ++r) {
          for (int c = 0; c < size.width; ++c) {
            const float e = expected.at<float>(r, c), o = ours.at<float>(r, c);
            ASSERT_LE(std::abs(o - e), 1e-6 * (1.0 + e))
                << "sigma " << sigma << " size " << size << " at " << r << ", " << c;
            spread += e != 0.0f;
          }
        }
        EXPECT_EQ(cv::countNonZero(ours), spread) << sigma << " " << size;
        EXPECT_EQ(cv::countNonZero(ours != DefinitionBlur(image, sigma)), 0)
            << sigma << " " << size;
      }
    }
  }
}

}  // namespace
}  // namespace stereoped::common
