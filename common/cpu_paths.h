#pragma once
// STEREOPED_CPU, the one switch over the hot loops' instruction-set paths (the verifier's
// convolution, verifier/conv_gemm.h; the matcher's one-pass rectification,
// stereo/remap_halving.h): generic, avx2, avx512 or avx512_bf16 forces that path where it is
// built in and the CPU has it (tests; comparing machines). Unset or empty: the fastest there is.

namespace stereoped::common {

// Whether STEREOPED_CPU lets a loop take `path`: unset or empty, naming `path`, or naming
// avx512_bf16 when `path` is avx512 (its float kernels are avx512's). Whether the CPU has it is
// the caller's question.
bool CpuPathAllowed(const char* path);

}  // namespace stereoped::common
