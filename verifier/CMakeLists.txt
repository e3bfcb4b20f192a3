# The verifier stage: jointDeep (network, weights file, trainer) and OpenCV's HOG baseline.
stereoped_add_library(stereoped_verifier
  SOURCES
    jointdeep_architecture.cc
    jointdeep_params.cc
    jointdeep_conv.cc
    jointdeep_pool.cc
    jointdeep_parts.cc
    jointdeep_visibility.cc
    jointdeep_network.cc
    jointdeep_input.cc
    jointdeep_weights.cc
    window_crop.cc
    candidate_boxes.cc
    verifier.cc
    jointdeep_verifier.cc
    hog_verifier.cc
  PUBLIC_DEPS opencv_core
  PRIVATE_DEPS Eigen3::Eigen opencv_imgproc opencv_objdetect)

# The conv GEMM dominates the verifier's time. Optimise this target alone (never global flags):
# -O3 always, AVX2/FMA when the compiler takes the flags and the build machine runs them.
# The public headers hold no Eigen types, so callers built without these flags share no Eigen
# object layout with this library.
include(CheckCXXCompilerFlag)
include(CheckCXXSourceRuns)
check_cxx_compiler_flag("-mavx2 -mfma" STEREOPED_COMPILER_HAS_AVX2_FMA)
set(_stereoped_avx2_default OFF)
if(STEREOPED_COMPILER_HAS_AVX2_FMA AND NOT CMAKE_CROSSCOMPILING)
  check_cxx_source_runs("
    int main() { __builtin_cpu_init(); return __builtin_cpu_supports(\"avx2\") && __builtin_cpu_supports(\"fma\") ? 0 : 1; }"
    STEREOPED_CPU_RUNS_AVX2_FMA)
  if(STEREOPED_CPU_RUNS_AVX2_FMA)
    set(_stereoped_avx2_default ON)
  endif()
endif()
option(STEREOPED_VERIFIER_AVX2 "Build the verifier with -mavx2 -mfma" ${_stereoped_avx2_default})
target_compile_options(stereoped_verifier PRIVATE -O3)
if(STEREOPED_VERIFIER_AVX2)
  target_compile_options(stereoped_verifier PRIVATE -mavx2 -mfma)
endif()
