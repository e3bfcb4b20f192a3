// libFuzzer target: the jointDeep verifier weights reader (io::ParseJointDeepWeights).
#include "io/jointdeep_weights_io.h"
#include "tests/fuzz/fuzz_support.h"
#include "verifier/jointdeep_weights.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  stereoped::fuzz::ExpectParsedOrRejected([&] {
    stereoped::io::ParseJointDeepWeights(stereoped::fuzz::AsText(data, size), "fuzz.txt");
  });
  return 0;
}
