#pragma once
// The rectified camera of the detector tests: 640x480, f = 500 px, the principal point at the
// centre, a 0.4 m baseline (about Bahnhof's).

#include <opencv2/core.hpp>

#include "stereo/rectified_geometry.h"

namespace stereoped::detector {

inline stereo::RectifiedGeometry VgaCamera() {
  stereo::RectifiedGeometry g;
  g.f_px = 500;
  g.cx_px = 320;
  g.cy_px = 240;
  g.baseline_m = 0.4;
  g.size = cv::Size(640, 480);
  return g;
}

}  // namespace stereoped::detector
