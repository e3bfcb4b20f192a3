#include "app/shared_data.h"

#include <cstdlib>

#include "io/data_dirs.h"

namespace stereoped::app {

std::string SharedDataDir() {
  const char* env = std::getenv("STEREOPED_DATA_DIR");
  if (env != nullptr && *env != '\0') return env;
  return io::BesideProgram("share/stereoped-shared-data");
}

}  // namespace stereoped::app
