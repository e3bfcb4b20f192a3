// libFuzzer target: the ETH cam1.cal / cam2.cal pair reader (io::ReadEthCalRig). The input is
// cam1.cal's text, a line "--", then cam2.cal's text (no separator: both files get the input).
#include "io/rig_io.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text = stereoped::fuzz::AsText(data, size);
  const size_t split = text.find("\n--\n");
  const std::string cam1 = split == std::string::npos ? text : text.substr(0, split);
  const std::string cam2 = split == std::string::npos ? text : text.substr(split + 4);
  const std::string path1 = stereoped::fuzz::WriteScratchFile("cam1.cal", cam1);
  const std::string path2 = stereoped::fuzz::WriteScratchFile("cam2.cal", cam2);
  stereoped::fuzz::ExpectParsedOrRejected([&] { stereoped::io::ReadEthCalRig(path1, path2); });
  return 0;
}
