# The verifier stage: jointDeep (network, weights file) and OpenCV's HOG baseline.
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
    window_crop.cc
    candidate_boxes.cc
    verifier.cc
    jointdeep_verifier.cc
    hog_verifier.cc
  PUBLIC_DEPS opencv_core
  PRIVATE_DEPS Eigen3::Eigen opencv_imgproc opencv_objdetect)

# The conv GEMM dominates the verifier's time. Optimise this target alone (never global flags):
# -O3 always; AVX2/FMA and AVX-512 when the compiler takes the flags and the build machine runs
# them (measured here: forward pass 0.62 ms with AVX2/FMA, 0.37 ms with AVX-512). The binary then
# needs such a CPU; turn the options off to build for another machine. The public headers hold no
# Eigen types, so callers built without these flags share no Eigen object layout with this library.
include(CheckCXXCompilerFlag)
include(CheckCXXSourceRuns)
function(stereoped_cpu_runs result flags features)
  set(${result} OFF PARENT_SCOPE)
  check_cxx_compiler_flag("${flags}" ${result}_COMPILER)
  if(NOT ${result}_COMPILER OR CMAKE_CROSSCOMPILING)
    return()
  endif()
  set(test "")
  foreach(f ${features})
    string(APPEND test " && __builtin_cpu_supports(\"${f}\")")
  endforeach()
  check_cxx_source_runs("int main() { __builtin_cpu_init(); return (1 ${test}) ? 0 : 1; }"
                        ${result}_CPU)
  if(${result}_CPU)
    set(${result} ON PARENT_SCOPE)
  endif()
endfunction()
stereoped_cpu_runs(STEREOPED_HAVE_AVX2_FMA "-mavx2 -mfma" "avx2;fma")
stereoped_cpu_runs(STEREOPED_HAVE_AVX512 "-mavx512f -mavx512dq" "avx512f;avx512dq")
option(STEREOPED_VERIFIER_AVX2 "Build the verifier with -mavx2 -mfma" ${STEREOPED_HAVE_AVX2_FMA})
option(STEREOPED_VERIFIER_AVX512 "Build the verifier with -mavx512f -mavx512dq"
       ${STEREOPED_HAVE_AVX512})
target_compile_options(stereoped_verifier PRIVATE -O3)
if(STEREOPED_VERIFIER_AVX2)
  target_compile_options(stereoped_verifier PRIVATE -mavx2 -mfma)
endif()
if(STEREOPED_VERIFIER_AVX512)
  target_compile_options(stereoped_verifier PRIVATE -mavx512f -mavx512dq)
endif()
