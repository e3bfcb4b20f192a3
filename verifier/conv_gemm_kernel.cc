// Compiled once per instruction set (verifier/CMakeLists.txt): STEREOPED_GEMM_SUFFIX names the
// entry points. Only the two entry points are visible; everything else is hidden, then made
// local, so that this object's Eigen code (compiled with its own instruction set) is never
// merged with another object's.

// Eigen packs a GEMM's operands into blocks it allocates per call when they exceed this many
// bytes, on the heap, else on the stack. The conv layer's right-hand block is 243 x 1520 floats
// (1.5 MB): on the stack it costs no allocation per verified window and touches no fresh pages
// (under AddressSanitizer every such block was a fresh mmap, 4-5 ms of page faults per call).
// Only this object sees the value: its Eigen code is never merged with another object's.
#define EIGEN_STACK_ALLOCATION_LIMIT (2 * 1024 * 1024)
#include <Eigen/Core>

#define STEREOPED_CAT2(a, b) a##b
#define STEREOPED_CAT(a, b) STEREOPED_CAT2(a, b)
#define STEREOPED_ENTRY(name) STEREOPED_CAT(name, STEREOPED_GEMM_SUFFIX)

namespace {
using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
}  // namespace

// t = tanh(A B + bias), abs_t = |t|: the convolution layer's forward pass after im2col.
extern "C" __attribute__((visibility("default"))) void STEREOPED_ENTRY(stereoped_conv_gemm_)(
    int m, int n, int k, const float* a, const float* b, const float* bias, float* t,
    float* abs_t) {
  const Eigen::Map<const RowMatrix> am(a, m, k);
  const Eigen::Map<const RowMatrix> bm(b, k, n);
  const Eigen::Map<const Eigen::VectorXf> bv(bias, m);
  Eigen::Map<RowMatrix> tm(t, m, n);
  Eigen::Map<RowMatrix> absm(abs_t, m, n);
  tm.noalias() = am * bm;
  tm.colwise() += bv;
  tm = tm.array().tanh();
  absm = tm.array().abs();
}

extern "C" __attribute__((visibility("default"))) void STEREOPED_ENTRY(stereoped_conv_gemm_abt_)(
    int m, int n, int k, const float* a, const float* b, float* c) {
  const Eigen::Map<const RowMatrix> am(a, m, k);
  const Eigen::Map<const RowMatrix> bm(b, n, k);
  Eigen::Map<RowMatrix> cm(c, m, n);
  cm.noalias() += am * bm.transpose();
}
