#pragma once
// Depth-guided appearance proposals (after the predecessor's groundHOG, which slid its HOG
// window only over positions and scales of a person standing on the ground plane): for each ROI,
// full-body boxes at the lateral positions where its object points have a person's mass, with
// the foot on the ground plane at the points' depth and the height of a standing person. An
// appearance classifier then scores them; they find the people whose depth silhouette the
// templates miss (far people with no head in the depth, people merged with a pole or a sign).

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "detector/index_groups.h"
#include "detector/roi_extractor.h"
#include "groundplane/ground_plane.h"
#include "groundplane/structure_labeler.h"
#include "stereo/rectified_geometry.h"

namespace stereoped::detector {

struct ProposalOptions {
  bool enabled = true;
  // The box height is the 98th percentile of the proposal's points' heights above the ground
  // when it lies within the heights of a standing adult; above, the tallest (a pole beside the
  // person reaches the top of the object band); below, the nominal height (a far person's head
  // often has no stereo depth).
  double min_person_height_m = 1.5;
  double max_person_height_m = 2.0;
  double nominal_person_height_m = 1.75;
  // The lateral mass profile (ground x, area weights) is binned at bin_m and summed over a
  // window as wide as a person (shoulders and arms, ~0.5 m); its local maxima at least
  // min_separation_m apart, holding at least min_peak_fraction of the ROI's strongest, are the
  // proposals' positions, at most max_per_roi of them.
  double bin_m = 0.05;
  double person_width_m = 0.5;
  double min_separation_m = 0.4;
  double min_peak_fraction = 0.5;
  int max_per_roi = 2;
  // Duplicates (full-body IoU): a proposal overlapping a template detection that is verified
  // anyway by more than this is not scored, and of two kept detections overlapping by more
  // than this the lower-scored one is dropped (the frame loop applies both).
  double duplicate_iou = 0.5;
  // Duplicates on the ground: two kept detections (not both template matches) whose feet are
  // closer than a person's shoulder breadth laterally (adults' is 0.40-0.46 m, so two people
  // side by side stand at least that far apart) and within duplicate_depth_m (a body's depth)
  // plus three standard deviations of the stereo depth noise in depth are one person; the
  // lower-scored one is dropped. Two proposals of one ROI may lie min_separation_m apart, and a
  // verifier trained on boxes that are off by the detector's error accepts both on one person.
  double duplicate_lateral_m = 0.45;
  double duplicate_depth_m = 1.0;

  // Throws std::invalid_argument("ProposalOptions::field. Violated constraint: ...").
  void Check() const;
};

struct Proposal {
  cv::Rect2d full_body_box;  // rectified left image px: head top to the foot on the plane
  Eigen::Vector3d ground_point = Eigen::Vector3d::Zero();  // foot on the plane, camera frame
  Eigen::Vector2d ground_xz = Eigen::Vector2d::Zero();     // GroundCoordinates of the foot
  double depth_m = 0;                                      // z of the foot point
  double height_m = 0;                                     // the person height the box assumes
  int roi_index = -1;
};

struct ProposalInput {
  const std::vector<groundplane::ObjectPoint>* object_points = nullptr;
  const std::vector<int>* point_roi = nullptr;  // RoiResult::point_roi
  const std::vector<Roi>* rois = nullptr;
  groundplane::GroundPlane plane;
  stereo::RectifiedGeometry geometry;
  double full_body_aspect = 0.38;  // box width / height (the template bank's)
};

struct ProposalResult {
  std::vector<Proposal> proposals;  // by ROI, then left to right
};

// The buffers ProposePeople works in, kept by a caller that proposes every frame.
struct ProposalScratch {
  IndexGroups by_roi;  // the object points of each ROI
  std::vector<int> order, peaks;
  std::vector<float> heights, depths;
  std::vector<double> mass, window;
};

// Throws std::invalid_argument for bad options; an input without points gives no proposals.
ProposalResult ProposePeople(const ProposalInput& input, const ProposalOptions& options);
// The same into `out`, reusing its vector and `scratch`: no allocation once they have grown.
void ProposePeople(const ProposalInput& input, const ProposalOptions& options,
                   ProposalScratch* scratch, ProposalResult* out);

}  // namespace stereoped::detector
