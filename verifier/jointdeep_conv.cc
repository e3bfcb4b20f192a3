#include "verifier/jointdeep_conv.h"

#include <Eigen/Core>
#include <cstring>

#include "verifier/conv_gemm.h"
#include "verifier/lane_sum.h"

namespace stereoped::verifier {
namespace {
using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
}  // namespace

void Im2Col(const ConvGeometry& g, const float* input, float* cols_out) {
  const int out_rows = g.out_rows(), out_cols = g.out_cols();
  const size_t n = static_cast<size_t>(g.positions());
  // Each row of the column matrix is the input shifted by (ky, kx): out_rows runs of out_cols
  // contiguous floats, so the copy is a few memcpy per row.
  for (int c = 0; c < g.channels; ++c) {
    const float* plane = input + static_cast<size_t>(c) * g.rows * g.cols;
    for (int ky = 0; ky < g.kernel; ++ky) {
      for (int kx = 0; kx < g.kernel; ++kx) {
        float* dst = cols_out + ((static_cast<size_t>(c) * g.kernel + ky) * g.kernel + kx) * n;
        for (int y = 0; y < out_rows; ++y) {
          std::memcpy(dst + static_cast<size_t>(y) * out_cols, plane + (y + ky) * g.cols + kx,
                      sizeof(float) * out_cols);
        }
      }
    }
  }
}

void ConvTanhForward(const ConvGeometry& g, const float* cols, const float* w, const float* b,
                     float* t, float* a) {
  // GEMM, bias, tanh and |.| on the best instruction set the CPU has (verifier/conv_gemm.h).
  ConvTanhGemm(g.maps, g.positions(), g.patch(), w, cols, b, t, a);
}

void ConvTanhBackward(const ConvGeometry& g, const float* cols, const float* t, float* d_a,
                      float* d_w, float* d_b) {
  const Eigen::Map<const RowMatrix> tm(t, g.maps, g.positions());
  Eigen::Map<RowMatrix> dm(d_a, g.maps, g.positions());
  // d|tanh u|/du = sign(t) (1 - t^2); at t = 0 the subgradient 0 is used.
  dm = dm.array() * tm.array().sign() * (1.0f - tm.array().square());
  Eigen::Map<Eigen::VectorXf> db(d_b, g.maps);
  ConvGemmAddABt(g.maps, g.patch(), g.positions(), d_a, cols, d_w);  // dw += dm * cols^T
  // Row sums in a fixed order (verifier/lane_sum.h).
  for (int m = 0; m < g.maps; ++m) {
    const float* row = d_a + static_cast<size_t>(m) * g.positions();
    const float sum = LaneSum(g.positions(), [row](int i) { return row[i]; });
    db[m] += sum;
  }
}

}  // namespace stereoped::verifier
