// libFuzzer target: the OpenCV FileStorage YAML rig reader (io::ReadOpenCvYamlRig).
#include "io/rig_io.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path =
      stereoped::fuzz::WriteScratchFile("rig.yaml", stereoped::fuzz::AsText(data, size));
  stereoped::fuzz::ExpectParsedOrRejected([&] { stereoped::io::ReadOpenCvYamlRig(path); });
  return 0;
}
