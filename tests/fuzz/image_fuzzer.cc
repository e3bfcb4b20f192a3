// libFuzzer target: the PNG / JPEG / PPM decoder (io::DecodeImage) in its three modes; a
// decoded image must have the size and type the mode promises.
#include <cstdlib>

#include "io/image_codec.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes = stereoped::fuzz::AsText(data, size);
  using stereoped::io::ImageMode;
  for (const ImageMode mode : {ImageMode::kColor, ImageMode::kGray, ImageMode::kUnchanged}) {
    stereoped::fuzz::ExpectParsedOrRejected([&] {
      const cv::Mat image = stereoped::io::DecodeImage(bytes, mode, "fuzz.img");
      if (image.empty()) std::abort();  // an image or an exception, never an empty one
      if (mode == ImageMode::kColor && image.type() != CV_8UC3) std::abort();
      if (mode == ImageMode::kGray && image.type() != CV_8UC1) std::abort();
    });
  }
  return 0;
}
