#include "verifier/conv_gemm.h"

#include <cstdlib>
#include <cstring>

extern "C" {
void stereoped_conv_gemm_generic(int m, int n, int k, const float* a, const float* b,
                                 const float* bias, float* t, float* abs_t);
void stereoped_conv_gemm_abt_generic(int m, int n, int k, const float* a, const float* b, float* c);
#ifdef STEREOPED_HAVE_GEMM_AVX2
void stereoped_conv_gemm_avx2(int m, int n, int k, const float* a, const float* b,
                              const float* bias, float* t, float* abs_t);
void stereoped_conv_gemm_abt_avx2(int m, int n, int k, const float* a, const float* b, float* c);
#endif
#ifdef STEREOPED_HAVE_GEMM_AVX512
void stereoped_conv_gemm_avx512(int m, int n, int k, const float* a, const float* b,
                                const float* bias, float* t, float* abs_t);
void stereoped_conv_gemm_abt_avx512(int m, int n, int k, const float* a, const float* b, float* c);
#endif
}

namespace stereoped::verifier {
namespace {

using TanhGemm = void (*)(int, int, int, const float*, const float*, const float*, float*, float*);
using Gemm = void (*)(int, int, int, const float*, const float*, float*);

struct Path {
  const char* name;
  TanhGemm ab;
  Gemm abt;
};

Path Choose() {
  const char* forced = std::getenv("STEREOPED_CPU");
  const auto allowed = [&](const char* name) {
    return forced == nullptr || *forced == '\0' || std::strcmp(forced, name) == 0;
  };
  __builtin_cpu_init();
#ifdef STEREOPED_HAVE_GEMM_AVX512
  if (allowed("avx512") && __builtin_cpu_supports("avx512f") &&
      __builtin_cpu_supports("avx512dq")) {
    return {"avx512", stereoped_conv_gemm_avx512, stereoped_conv_gemm_abt_avx512};
  }
#endif
#ifdef STEREOPED_HAVE_GEMM_AVX2
  if (allowed("avx2") && __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
    return {"avx2", stereoped_conv_gemm_avx2, stereoped_conv_gemm_abt_avx2};
  }
#endif
  return {"generic", stereoped_conv_gemm_generic, stereoped_conv_gemm_abt_generic};
}

const Path& Chosen() {
  static const Path path = Choose();
  return path;
}

}  // namespace

void ConvTanhGemm(int m, int n, int k, const float* a, const float* b, const float* bias, float* t,
                  float* abs_t) {
  Chosen().ab(m, n, k, a, b, bias, t, abs_t);
}

void ConvGemmAddABt(int m, int n, int k, const float* a, const float* b, float* c) {
  Chosen().abt(m, n, k, a, b, c);
}

std::string ConvGemmPath() { return Chosen().name; }

}  // namespace stereoped::verifier
