#pragma once
// jointDeep's first layer: a valid convolution computed as im2col + one float GEMM (Eigen),
// with the activation |tanh(z + b)|. The backward pass gives the weight and bias gradients
// (the input is the image: no input gradient is needed).

namespace stereoped::verifier {

struct ConvGeometry {
  int channels = 3;
  int rows = 84;
  int cols = 28;
  int kernel = 9;
  int maps = 64;

  int out_rows() const { return rows - kernel + 1; }
  int out_cols() const { return cols - kernel + 1; }
  int patch() const { return channels * kernel * kernel; }   // GEMM inner dimension
  int positions() const { return out_rows() * out_cols(); }  // GEMM columns
};

// input: channels x rows x cols. cols_out: patch() x positions(), row-major; row (c, ky, kx),
// column (y, x) of the output.
void Im2Col(const ConvGeometry& g, const float* input, float* cols_out);

// w: maps x patch(), b: maps. Writes t = tanh(w * cols + b) and a = |t|, each maps x positions().
void ConvTanhForward(const ConvGeometry& g, const float* cols, const float* w, const float* b,
                     float* t, float* a);

// d_a: dL/da (maps x positions), overwritten with dL/dz. Adds dL/dw to d_w and dL/db to d_b.
void ConvTanhBackward(const ConvGeometry& g, const float* cols, const float* t, float* d_a,
                      float* d_w, float* d_b);

}  // namespace stereoped::verifier
