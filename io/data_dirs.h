#pragma once
// Where the data lives, found one way everywhere (the subcommands, the public interface, the
// benchmarks and the tests):
//  - the project's own data (template banks, verifier weights, configs: the repository's data/):
//    $STEREOPED_SHARE_DIR when set, else share/stereoped beside the running program's folder
//    (PREFIX/bin/../share/stereoped once installed; the build tree links build/<preset>/share/
//    stereoped to the source tree's data/ so its bin/ finds it the same way);
//  - the shared research data (../shared/data; research-only licences, never installed):
//    $STEREOPED_DATA_DIR when set, else share/stereoped-shared-data beside the program's folder
//    (a link the build tree makes to the STEREOPED_DATA_DIR CMake cache variable).
// A program that embeds libstereoped.so also knows the share/stereoped beside that library
// (the Detector registers it when it is built), the third place looked at.
// No path of the build machine is compiled into the libraries.

#include <string>

namespace stereoped::io {

// Throws std::runtime_error naming the places looked at when neither exists.
std::string ProjectDataDir();
// Empty when neither exists (only tests, benchmarks and training need it).
std::string SharedDataDir();
// The folder of the running program (/proc/self/exe); empty when it cannot be read.
std::string ProgramDir();
// Adds a place ProjectDataDir() looks at after the two above; returns true.
bool RegisterPackageDataDir(const std::string& dir);

}  // namespace stereoped::io
