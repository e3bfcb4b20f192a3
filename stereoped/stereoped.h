#pragma once
// stereoped's public interface: the whole frame loop as one object, for programs that embed the
// detector (a ROS node, a robot's perception process). Build it from a rig (a file any
// `stereoped run --calib` reads, or a value) and options; feed it raw left/right pairs; get the
// people as boxes in the raw left image with their scores, depth and position on the ground.
//
//   stereoped::Detector detector = stereoped::Detector::FromRigFile("rig.yaml");
//   const stereoped::FrameResult r = detector.Process(left_bgr, right_bgr, stamp_s);
//   for (const stereoped::Person& p : r.people) use(p.box, p.score, p.depth_m);
//
// Link `stereoped::stereoped` (find_package(stereoped)). One Detector per thread: it keeps its
// buffers, the ground plane's temporal prior and the verifier's scratch between frames.

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "calib/stereo_rig.h"
#include "io/data_dirs.h"
#include "pipeline/pipeline_config.h"

namespace stereoped {

struct DetectorOptions {
  // Every stage's options; the defaults are the README's (`stereoped run` without --config).
  pipeline::PipelineConfig config;
  // Template bank and jointDeep weights; empty: the installed ones (share/stereoped, or
  // $STEREOPED_SHARE_DIR).
  std::string templates_path;
  std::string verifier_weights_path;
};

// One person found in a frame.
struct Person {
  cv::Rect2d box;                // full body, raw (unrectified) left image px
  double score = 0;              // the decision rule's final score, in [0, 1]
  double depth_score = 0;        // the depth evidence (template match, or a proposal's)
  double appearance_score = -1;  // the verifier's probability; -1 when not verified
  double depth_m = 0;            // distance along the optical axis, metres
  double ground_x_m = 0;         // position of the feet on the ground plane, metres (x right,
  double ground_z_m = 0;         // z ahead; GroundPlane::GroundCoordinates)
  std::string source;            // "template" | "proposal" | "track" (a predicted box)
  // Tracking (config.tracking, on by default): the person's track id (stable from frame to
  // frame; -1 with tracking off), its state ("tentative", "confirmed", "coasting") and velocity
  // over the ground plane (m/s, x right, z ahead; relative to the camera, whose motion the
  // detector does not know).
  int track_id = -1;
  std::string track_state;
  double velocity_x_mps = 0, velocity_z_mps = 0;
};

struct StageTime {
  std::string stage;  // "rectify", "disparity", ..., "verifier"
  double ms = 0;
};

struct FrameResult {
  double timestamp_s = 0;
  std::vector<Person> people;     // by score, highest first
  bool ground_estimated = false;  // false: a fixed or fallback plane
  double camera_height_m = 0, pitch_deg = 0, roll_deg = 0;
  std::vector<StageTime> timing;  // filled when Process is asked for it
};

class Detector {
 public:
  // Reads the rig file (OpenCV YAML, ETH .proto.txt, ETH cam1.cal, KITTI calib.txt), the bank and
  // the weights. Throws std::invalid_argument / std::runtime_error naming the file and the
  // problem.
  static Detector FromRigFile(const std::string& rig_path, const DetectorOptions& options = {});
  // A rig without an image size takes the first frame's.
  explicit Detector(const calib::StereoRig& rig, const DetectorOptions& options = {});
  ~Detector();
  Detector(Detector&&) noexcept;
  Detector& operator=(Detector&&) noexcept;

  // left, right: raw 8-bit BGR (or gray) images of the rig's size. `timestamp_s` (> 0) places
  // the frame in time for the tracker; 0: frames are config.tracking.frame_interval_s apart.
  // Throws std::invalid_argument for an empty image or a size other than the rig's.
  FrameResult Process(const cv::Mat& left, const cv::Mat& right, double timestamp_s = 0.0,
                      bool with_timing = false);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

#ifdef STEREOPED_PACKAGE_SHARE_DIR
// Set by find_package(stereoped) to the package's share/stereoped: registered once per program
// (internal linkage, so every file that includes this header may hold one) as the last place the
// installed banks and weights are looked for.
namespace {
[[maybe_unused]] const bool kStereopedPackageDataRegistered =
    io::RegisterPackageDataDir(STEREOPED_PACKAGE_SHARE_DIR);
}  // namespace
#endif

}  // namespace stereoped
