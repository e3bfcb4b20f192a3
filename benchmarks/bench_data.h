#pragma once
#include <cstdio>
#include <cstdlib>
#include <string>

namespace stereoped::bench {

inline std::string DataPath(const std::string& relative) {
  const char* env = std::getenv("STEREOPED_DATA_DIR");
  return std::string(env && *env ? env : STEREOPED_DATA_DIR_COMPILED) + "/" + relative;
}

inline std::string BahnhofImage(int frame, int camera) {
  char name[96];
  std::snprintf(name, sizeof(name), "eth_bahnhof/stereo_pairs/image_%08d_%d.png", frame, camera);
  return DataPath(name);
}

inline const char* kBahnhofCalib = "eth_bahnhof/calibration/stereo_calibration_bahnhof.proto.txt";

}  // namespace stereoped::bench
