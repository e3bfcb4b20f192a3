#pragma once
// The frame loop's stages, built once per rig and run once per frame.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/pipeline_config.h"
#include "app/sequence.h"
#include "app/timing.h"
#include "calib/stereo_rig.h"
#include "detector/roi_extractor.h"
#include "detector/template_bank.h"
#include "detector/upper_body_detector.h"
#include "groundplane/ground_plane_estimator.h"
#include "groundplane/structure_labeler.h"
#include "stereo/depth_projector.h"
#include "stereo/disparity_estimator.h"
#include "stereo/rectifier.h"
#include "verifier/verifier.h"

namespace stereoped::app {

// A detection as the outputs carry it: the detector's, with its boxes in the raw left image.
struct FrameDetection {
  detector::Detection detection;  // rectified-image boxes
  cv::Rect2d full_body_raw;
  cv::Rect2d upper_body_raw;
  double detector_score = 0;      // before any verification
  // "detector" (score >= th_soft), "unverified" (in [th_hard, th_soft), no verifier) or
  // "verifier" (its score replaced the detector's).
  std::string decided_by;
  cv::Rect2d verifier_box;        // the candidate the verifier scored best (raw image px)
};

struct FrameOutput {
  stereo::RectifiedPair rectified;  // 8-bit gray
  stereo::DisparityResult disparity;
  stereo::DepthResult depth;
  groundplane::GroundPlaneResult ground;
  groundplane::StructureLabelingResult labels;
  detector::RoiResult rois;
  detector::DetectorResult detector;
  std::vector<FrameDetection> detections;  // accepted (score >= th_hard), by score
};

class FramePipeline {
 public:
  // `rig.image_size` must be set. Throws std::invalid_argument for a bad rig or config.
  // Without a bank the pipeline stops after the ROIs (template training uses that). The
  // verifier (config.verifier.kind) reads `verifier_weights` when it is jointdeep.
  FramePipeline(const PipelineConfig& config, const calib::StereoRig& rig,
                std::optional<detector::TemplateBank> bank,
                const std::string& verifier_weights = "");

  // The timing columns, in pipeline order.
  static std::vector<std::string> StageNames();

  // The result stays valid until the next call: its buffers are reused from frame to frame,
  // because fresh pages (first touch) cost more than some stages' work.
  const FrameOutput& Process(const StereoImages& images, TimingRecorder* timing);

  const stereo::Rectifier& rectifier() const { return rectifier_; }
  bool has_verifier() const { return verifier_ != nullptr; }

 private:
  PipelineConfig config_;
  stereo::Rectifier rectifier_;
  stereo::DisparityEstimator disparity_;
  stereo::DepthProjector depth_;
  groundplane::GroundPlaneEstimator ground_;
  groundplane::StructureLabeler labeler_;
  detector::RoiExtractor roi_;
  std::optional<detector::UpperBodyDetector> detector_;
  std::unique_ptr<verifier::Verifier> verifier_;
  FrameOutput out_;
  cv::Mat gray_[2];
};

}  // namespace stereoped::app
