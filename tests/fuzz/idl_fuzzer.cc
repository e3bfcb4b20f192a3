// libFuzzer target: the .idl annotation/detection reader (app::ParseIdl) and the frame-index
// lookup on the names it read.
#include "app/idl.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<stereoped::app::IdlFrame> frames;
  stereoped::fuzz::ExpectParsedOrRejected(
      [&] { frames = stereoped::app::ParseIdl(stereoped::fuzz::AsText(data, size), "fuzz.idl"); });
  for (const stereoped::app::IdlFrame& f : frames) stereoped::app::FrameIndexFromName(f.name);
  return 0;
}
