// libFuzzer target: the stereoped template bank reader (detector::ParseTemplateBank).
#include "detector/template_bank_io.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  stereoped::fuzz::ExpectParsedOrRejected([&] {
    stereoped::detector::ParseTemplateBank(stereoped::fuzz::AsText(data, size), "fuzz.yaml");
  });
  return 0;
}
