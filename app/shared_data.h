#pragma once
// The shared research data (../shared/data; research-only licences, never installed), for the
// tools that train and compare on it: $STEREOPED_DATA_DIR when set, else
// share/stereoped-shared-data beside the program's folder (a link the build tree makes to the
// STEREOPED_DATA_DIR CMake cache variable). The tests and benchmarks have their own lookup.

#include <string>

namespace stereoped::app {

// Empty when neither exists.
std::string SharedDataDir();

}  // namespace stereoped::app
