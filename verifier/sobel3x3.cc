#include "verifier/sobel3x3.h"

#include <opencv2/core.hpp>
#include <stdexcept>

namespace stereoped::verifier {
namespace {

int Reflect101(int p, int len) { return cv::borderInterpolate(p, len, cv::BORDER_REFLECT_101); }

}  // namespace

void Sobel3x3(const cv::Mat& src, cv::Mat* gx, cv::Mat* gy, Sobel3x3Scratch* scratch) {
  if (src.type() != CV_32FC1 || src.empty()) {
    throw std::invalid_argument("Sobel3x3: the image must be a non-empty CV_32FC1");
  }
  const int rows = src.rows, cols = src.cols;
  scratch->row_dx.create(rows, cols, CV_32F);
  scratch->row_smooth.create(rows, cols, CV_32F);
  gx->create(rows, cols, CV_32F);
  gy->create(rows, cols, CV_32F);
  // Row pass: [-1 0 1] and [1 2 1] along each row.
  for (int y = 0; y < rows; ++y) {
    const float* s = src.ptr<float>(y);
    float* dx = scratch->row_dx.ptr<float>(y);
    float* sm = scratch->row_smooth.ptr<float>(y);
    for (int x = 0; x < cols; ++x) {
      const float left = s[x > 0 ? x - 1 : Reflect101(-1, cols)];
      const float right = s[x + 1 < cols ? x + 1 : Reflect101(cols, cols)];
      dx[x] = right - left;
      sm[x] = left + right + s[x] * 2.0f;
    }
  }
  // Column pass: [1 2 1] down the x-derivative, [-1 0 1] down the smoothed rows.
  for (int y = 0; y < rows; ++y) {
    const int up = y > 0 ? y - 1 : Reflect101(-1, rows);
    const int down = y + 1 < rows ? y + 1 : Reflect101(rows, rows);
    const float* dx0 = scratch->row_dx.ptr<float>(up);
    const float* dx1 = scratch->row_dx.ptr<float>(y);
    const float* dx2 = scratch->row_dx.ptr<float>(down);
    const float* sm0 = scratch->row_smooth.ptr<float>(up);
    const float* sm2 = scratch->row_smooth.ptr<float>(down);
    float* ox = gx->ptr<float>(y);
    float* oy = gy->ptr<float>(y);
    for (int x = 0; x < cols; ++x) {
      ox[x] = dx0[x] + dx2[x] + dx1[x] * 2.0f;
      oy[x] = sm2[x] - sm0[x];
    }
  }
}

}  // namespace stereoped::verifier
