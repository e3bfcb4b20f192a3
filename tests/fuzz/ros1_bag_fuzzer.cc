// libFuzzer target: a ROS 1 bag file (run --bag): its records, chunks and index through our
// reader (io/ros1_bag_reader.h), then every message through the bag source's checks.
#include "io/frame_source.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace io = stereoped::io;
  using stereoped::fuzz::ExpectParsedOrRejected;
  const std::string path =
      stereoped::fuzz::WriteScratchFile("input.bag", stereoped::fuzz::AsText(data, size));
  ExpectParsedOrRejected([&] {
    auto source = io::OpenBag(path, "/l", "/r");
    stereoped::common::FrameInfo info;
    stereoped::common::StereoImages images;
    std::string reason;
    for (int i = 0; i < 100; ++i) {
      if (source->Next(&info, &images, &reason) == stereoped::common::SourceStatus::kEnd) break;
    }
  });
  ExpectParsedOrRejected([&] { io::ReadBagRig(path, "/l/image_raw", "/r/image_raw"); });
  return 0;
}
