#pragma once
// A trained jointDeep network: its shapes, its parameters, the input normalisation it was trained
// with and how it was trained. The weights file format is verifier/jointdeep_weights_io.h.

#include <map>
#include <string>

#include "verifier/jointdeep_architecture.h"
#include "verifier/jointdeep_input.h"
#include "verifier/jointdeep_params.h"

namespace stereoped::verifier {

struct JointDeepWeights {
  JointDeepArchitecture arch = DefaultJointDeepArchitecture();
  JointDeepParams params;
  JointDeepInputOptions input;                  // the input normalisation trained with
  std::map<std::string, std::string> training;  // settings and validation figures
};

}  // namespace stereoped::verifier
