#pragma once
// Access to the shared real data (../shared/data) from tests. A test whose data is missing
// fails under CI=true and skips elsewhere, naming the missing path.

#include <gtest/gtest.h>

#include <functional>
#include <string>

namespace stereoped::testing {

// STEREOPED_DATA_DIR from the environment, else the CMake cache variable of that name.
std::string DataRoot();
std::string DataPath(const std::string& relative);
bool DataExists(const std::string& relative);
// A file of the project's own data/ (banks, weights, configs), as the tests' environment points
// at it (STEREOPED_SHARE_DIR, set by ctest).
std::string ProjectDataPath(const std::string& relative);
bool RunningInCi();
// python3 (or $STEREOPED_PYTHON) imports matplotlib: the plots can be drawn.
bool MatplotlibAvailable();
// The command drew `png_path` (a PNG >= 800 px wide, its .plot.json beside it); without
// matplotlib only the .plot.json is expected, and under CI=true that is a failure.
void ExpectPlotDrawn(const std::string& png_path);
// A fresh empty folder under the system temp dir, unique per call.
std::string MakeTempDir(const std::string& tag);
void WriteText(const std::string& path, const std::string& text);
// The message of the std::invalid_argument `f` throws, or "no error".
std::string InvalidArgumentOf(const std::function<void()>& f);

}  // namespace stereoped::testing

#define STEREOPED_REQUIRE_DATA(relative)                                                \
  do {                                                                                  \
    if (!::stereoped::testing::DataExists(relative)) {                                  \
      if (::stereoped::testing::RunningInCi()) {                                        \
        FAIL() << "missing test data " << ::stereoped::testing::DataPath(relative);     \
      }                                                                                 \
      GTEST_SKIP() << "missing test data " << ::stereoped::testing::DataPath(relative); \
    }                                                                                   \
  } while (0)

// Plots are drawn by python3-matplotlib (scripts/install_deps.sh dev installs it): missing, a test
// that draws fails under CI=true and skips elsewhere.
#define STEREOPED_REQUIRE_MATPLOTLIB()                                                      \
  do {                                                                                      \
    if (!::stereoped::testing::MatplotlibAvailable()) {                                     \
      if (::stereoped::testing::RunningInCi()) FAIL() << "python3-matplotlib is missing";   \
      GTEST_SKIP() << "python3-matplotlib is missing (apt-get install python3-matplotlib)"; \
    }                                                                                       \
  } while (0)
