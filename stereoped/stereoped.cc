#include "stereoped/stereoped.h"

#include <optional>
#include <stdexcept>

#include "detector/template_bank_io.h"
#include "io/data_dirs.h"
#include "io/rig_io.h"
#include "io/sequence.h"
#include "pipeline/frame_pipeline.h"
#include "pipeline/timing.h"

namespace stereoped {

struct Detector::Impl {
  calib::StereoRig rig;
  DetectorOptions options;
  detector::TemplateBank bank;
  std::unique_ptr<pipeline::FramePipeline> pipeline;  // built on the first frame (image size)
};

Detector Detector::FromRigFile(const std::string& rig_path, const DetectorOptions& options) {
  return Detector(io::ReadStereoRig(rig_path), options);
}

Detector::Detector(const calib::StereoRig& rig, const DetectorOptions& options)
    : impl_(std::make_unique<Impl>()) {
  options.config.Check();
  impl_->rig = rig;
  impl_->options = options;
  const std::string data = options.templates_path.empty() || options.verifier_weights_path.empty()
                               ? io::ProjectDataDir()
                               : "";
  if (impl_->options.templates_path.empty()) {
    impl_->options.templates_path = data + "/templates/weighted.yaml";
  }
  if (impl_->options.verifier_weights_path.empty()) {
    impl_->options.verifier_weights_path = data + "/verifier/jointdeep.weights";
  }
  impl_->bank = detector::ReadAnyTemplateBank(impl_->options.templates_path);
  if (!impl_->rig.image_size.empty()) {
    impl_->pipeline = std::make_unique<pipeline::FramePipeline>(
        impl_->options.config, impl_->rig, impl_->bank, impl_->options.verifier_weights_path);
  }
}

Detector::~Detector() = default;
Detector::Detector(Detector&&) noexcept = default;
Detector& Detector::operator=(Detector&&) noexcept = default;

FrameResult Detector::Process(const cv::Mat& left, const cv::Mat& right, double timestamp_s,
                              bool with_timing) {
  if (left.empty() || right.empty()) throw std::invalid_argument("Detector::Process: empty image");
  if (left.size() != right.size()) {
    throw std::invalid_argument("Detector::Process: left and right images differ in size");
  }
  if (!impl_->pipeline) {
    calib::CheckImageSize(impl_->rig, left.size(), "the first left image");
    impl_->rig.image_size = left.size();
    impl_->pipeline = std::make_unique<pipeline::FramePipeline>(
        impl_->options.config, impl_->rig, impl_->bank, impl_->options.verifier_weights_path);
  } else if (left.size() != impl_->rig.image_size) {
    throw std::invalid_argument("Detector::Process: image size differs from the rig's");
  }
  io::StereoImages images;
  images.left = left;
  images.right = right;
  // A recorder per timed frame: a long-running detector keeps no history.
  std::optional<pipeline::TimingRecorder> recorder;
  if (with_timing) recorder.emplace(pipeline::FramePipeline::StageNames());
  pipeline::TimingRecorder* timing = recorder ? &*recorder : nullptr;
  if (timing) timing->BeginFrame("frame");
  // Tracking: the caller's timestamps when given (> 0), else frames tracking.frame_interval_s
  // apart.
  pipeline::FrameTime time;
  time.timestamp_s = timestamp_s;
  time.source_time = timestamp_s > 0;
  const pipeline::FrameOutput& out = impl_->pipeline->Process(images, timing, time);
  if (timing) timing->EndFrame();
  FrameResult result;
  result.timestamp_s = timestamp_s;
  result.ground_estimated = out.ground.estimated();
  result.camera_height_m = out.ground.plane.camera_height_m();
  result.pitch_deg = out.ground.plane.pitch_deg();
  result.roll_deg = out.ground.plane.roll_deg();
  for (const pipeline::FrameDetection& d : out.detections) {
    Person p;
    p.box = d.full_body_raw;
    p.score = d.detection.score;
    p.depth_score = d.depth_score;
    p.appearance_score = d.appearance_score;
    p.depth_m = d.detection.depth_m;
    p.ground_x_m = d.detection.ground_xz.x();
    p.ground_z_m = d.detection.ground_xz.y();
    p.source = pipeline::CandidateSourceName(d.source);
    p.track_id = d.track_id;
    if (d.track_id >= 0) {
      p.track_state = tracker::TrackStateName(d.track_state);
      p.velocity_x_mps = d.ground_velocity.x();
      p.velocity_z_mps = d.ground_velocity.y();
    }
    result.people.push_back(p);
  }
  if (timing) {
    const std::vector<std::string> stages = pipeline::FramePipeline::StageNames();
    const std::vector<double> ms = timing->LastFrameMs();
    for (size_t i = 0; i < stages.size() && i < ms.size(); ++i)
      result.timing.push_back({stages[i], ms[i]});
  }
  return result;
}

}  // namespace stereoped
