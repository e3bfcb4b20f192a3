#pragma once
// What libstereoped_opencv_extras.so exports: one C function returning a table of the calls in
// common/opencv_extras.h. The loader refuses a module whose `abi` or `size` differs from the
// program's (a module left from another build).

#include "common/opencv_extras.h"

namespace stereoped::common {

inline constexpr int kOpencvExtrasAbi = 1;

struct OpencvExtrasApi {
  int abi;
  size_t size;
  std::unique_ptr<VideoReader> (*open_video_file)(const std::string& path);
  std::unique_ptr<VideoReader> (*open_video_device)(int device);
  bool (*write_video_file)(const std::string& path, const std::string& fourcc, double fps,
                           const std::vector<cv::Mat>& frames);
  void (*fast_global_smoother)(const cv::Mat& guide, const cv::Mat& src, cv::Mat* dst,
                               double lambda, double sigma_color);
};

}  // namespace stereoped::common

#define STEREOPED_OPENCV_EXTRAS_ENTRY "stereoped_opencv_extras_api"
extern "C" const stereoped::common::OpencvExtrasApi* stereoped_opencv_extras_api();
