#include "calib/stereo_rig.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace stereoped::calib {
namespace {

void Fail(const StereoRig& rig, const std::string& what) {
  throw std::invalid_argument((rig.source.empty() ? std::string("calibration") : rig.source) +
                              ": " + what);
}

bool AllFinite(const cv::Mat& m) { return cv::checkRange(m, true, nullptr, -1e12, 1e12); }

void CheckCamera(const StereoRig& rig, const CameraModel& cam, const std::string& name) {
  if (!AllFinite(cv::Mat(cam.K))) Fail(rig, name + " camera matrix K has a NaN or Inf entry");
  if (!(cam.fx() > 0.0) || !(cam.fy() > 0.0)) {
    std::ostringstream msg;
    msg << name << " focal length fx=" << cam.fx() << " fy=" << cam.fy() << " must be > 0";
    Fail(rig, msg.str());
  }
  const cv::Matx33d& K = cam.K;
  if (K(1, 0) != 0.0 || K(2, 0) != 0.0 || K(2, 1) != 0.0 || K(2, 2) != 1.0) {
    Fail(rig, name + " camera matrix K must be upper triangular with K(2,2) = 1");
  }
  const int n = cam.D.total();
  if (cam.D.type() != CV_64F || (n != 4 && n != 5 && n != 8)) {
    Fail(rig, name + " distortion must have 4, 5 or 8 coefficients, got " + std::to_string(n));
  }
  if (!AllFinite(cam.D)) Fail(rig, name + " distortion has a NaN or Inf entry");
}

}  // namespace

void CheckRig(const StereoRig& rig) {
  CheckCamera(rig, rig.left, "left");
  CheckCamera(rig, rig.right, "right");
  if (!AllFinite(cv::Mat(rig.R)) || !AllFinite(cv::Mat(rig.t))) {
    Fail(rig, "rotation R or translation t has a NaN or Inf entry");
  }
  const double orthogonality = cv::norm(rig.R.t() * rig.R - cv::Matx33d::eye());
  if (orthogonality > 1e-3 || std::abs(cv::determinant(rig.R) - 1.0) > 1e-3) {
    std::ostringstream msg;
    msg << "R is not a rotation (|R^T R - I| = " << orthogonality
        << ", det = " << cv::determinant(rig.R) << ")";
    Fail(rig, msg.str());
  }
  if (!(rig.baseline_m() > 1e-4)) Fail(rig, "baseline |t| must be > 0.1 mm");
  if (rig.image_size.width < 0 || rig.image_size.height < 0) Fail(rig, "negative image size");
}

void CheckImageSize(const StereoRig& rig, const cv::Size& size, const std::string& image_path) {
  std::ostringstream msg;
  if (!rig.image_size.empty()) {
    if (size != rig.image_size) {
      msg << image_path << ": image is " << size.width << "x" << size.height << " but "
          << rig.source << " is calibrated for " << rig.image_size.width << "x"
          << rig.image_size.height;
      throw std::invalid_argument(msg.str());
    }
    return;
  }
  for (const CameraModel* cam : {&rig.left, &rig.right}) {
    const double cx = cam->K(0, 2), cy = cam->K(1, 2);
    // A principal point lies near the image centre (lens and sensor are centred to within a few
    // per cent); one in the outer quarters means the calibration is for another image size,
    // e.g. a 640x480 calibration used on 1920x1080 images (which would run and find nobody).
    const bool outside = cx <= 0 || cy <= 0 || cx >= size.width || cy >= size.height;
    const bool off_centre = std::abs(cx - size.width / 2.0) > 0.25 * size.width ||
                            std::abs(cy - size.height / 2.0) > 0.25 * size.height;
    if (outside || off_centre) {
      msg << image_path << ": image is " << size.width << "x" << size.height
          << " but the principal point (" << cx << ", " << cy << ") of " << rig.source << " lies "
          << (outside ? "outside it" : "far from its centre")
          << ": the calibration is for another image size (about "
          << static_cast<int>(std::lround(2 * cx)) << "x" << static_cast<int>(std::lround(2 * cy))
          << "?); calibrate this camera at this resolution (stereoped calibrate) or scale the "
             "images to the calibrated size";
      throw std::invalid_argument(msg.str());
    }
  }
}

}  // namespace stereoped::calib
