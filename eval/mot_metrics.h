#pragma once
// Multi-object tracking figures of a run's tracks against annotations: CLEAR-MOT (Bernardin &
// Stiefelhagen 2008: MOTA, MOTP, identity switches, fragmentations) and the identity measures
// (Ristani et al. 2016: IDF1, IDP, IDR).
//
// Annotations without identities (the ETH .idl files) are linked frame to frame first: the
// boxes of consecutive frames are paired one to one by IoU (>= link_iou, highest first), and a
// chain of pairs is one ground-truth person. People lower than min_height_px are "ignore": a
// track box on one counts neither way.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace stereoped::eval {

struct TrackBox {
  cv::Rect2d box;
  int id = -1;  // the track's id (hypotheses) or the person's (ground truth after linking)
};

struct TrackFrame {
  std::string name;  // the frame's annotation name
  std::vector<TrackBox> boxes;
};

struct MotOptions {
  double match_iou = 0.5;     // a hypothesis covers a person at this IoU or more
  double link_iou = 0.3;      // linking annotations of consecutive frames
  double min_height_px = 50;  // lower people are ignore
  void Check() const;
};

struct MotResult {
  int frames = 0, ground_truth = 0, hypotheses = 0;
  int matches = 0, misses = 0, false_positives = 0, id_switches = 0, fragmentations = 0;
  int people = 0;   // distinct linked persons (>= min height at least once)
  double mota = 0;  // 1 - (misses + false positives + id switches) / ground truth
  double motp = 0;  // mean IoU of the matches
  double idf1 = 0, idp = 0, idr = 0;
  int idtp = 0, idfp = 0, idfn = 0;
};

// The annotations' boxes with a person id each: linked across the frames in the order given
// (consecutive frames only; a person missing from a frame starts anew after it).
std::vector<TrackFrame> LinkAnnotations(const std::vector<TrackFrame>& annotations,
                                        double link_iou);

// `truth`: linked (ids set); `hypotheses`: the run's frames, each box with its track id. Frames
// are matched by name; hypotheses of frames the truth lacks are left out. Throws
// std::invalid_argument when no frame matches.
MotResult EvaluateTracks(const std::vector<TrackFrame>& truth,
                         const std::vector<TrackFrame>& hypotheses, const MotOptions& options);

}  // namespace stereoped::eval
