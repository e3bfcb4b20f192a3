// libFuzzer target: the predecessor's upper_body_template.yaml reader
// (detector::ReadPredecessorTemplate).
#include "detector/template_bank_io.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = stereoped::fuzz::WriteScratchFile("upper_body_template.yaml",
                                                             stereoped::fuzz::AsText(data, size));
  stereoped::fuzz::ExpectParsedOrRejected(
      [&] { stereoped::detector::ReadPredecessorTemplate(path); });
  return 0;
}
