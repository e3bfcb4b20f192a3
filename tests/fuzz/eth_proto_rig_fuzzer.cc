// libFuzzer target: the ETH/doppia protobuf-text rig reader (io::ReadEthProtoRig).
#include "io/rig_io.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path =
      stereoped::fuzz::WriteScratchFile("rig.proto.txt", stereoped::fuzz::AsText(data, size));
  stereoped::fuzz::ExpectParsedOrRejected([&] { stereoped::io::ReadEthProtoRig(path); });
  return 0;
}
