#pragma once
// Sums whose order does not depend on the pointers' alignment (Eigen's reductions peel to
// alignment, so their rounding would vary from run to run): 16 lanes, vectorised by the
// compiler, each lane summed in index order, then the lanes in lane order. The tail goes to the
// lanes by constant index, as the body does, so that the lanes stay in registers (indexed by a
// variable they would live on the stack, every access checked under AddressSanitizer).

namespace stereoped::verifier {

// The sum of term(i) for i in [0, n).
template <typename Term>
float LaneSum(int n, Term term) {
  float lanes[16] = {0};
  int k = 0;
  for (; k + 16 <= n; k += 16) {
    for (int j = 0; j < 16; ++j) lanes[j] += term(k + j);
  }
  for (int j = 0; j < 16; ++j) {
    if (k + j < n) lanes[j] += term(k + j);
  }
  float sum = 0;
  for (float l : lanes) sum += l;
  return sum;
}

}  // namespace stereoped::verifier
