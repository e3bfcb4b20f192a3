// libFuzzer target: the jointDeep verifier weights reader (verifier::ParseJointDeepWeights).
#include "tests/fuzz/fuzz_support.h"
#include "verifier/jointdeep_weights.h"
#include "verifier/jointdeep_weights_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  stereoped::fuzz::ExpectParsedOrRejected([&] {
    stereoped::verifier::ParseJointDeepWeights(stereoped::fuzz::AsText(data, size), "fuzz.txt");
  });
  return 0;
}
