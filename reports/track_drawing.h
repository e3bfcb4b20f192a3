#pragma once
// Pictures of tracks: a colour per track id, the trail of each person's feet in the overlays,
// and a bird's-eye view of every track on the ground plane.

#include <map>
#include <opencv2/core.hpp>
#include <vector>

#include "pipeline/people_tracking.h"

namespace stereoped::reports {

// A run's tracks, frame after frame.
class TrackHistory {
 public:
  void Add(const std::vector<pipeline::FrameTrack>& tracks);

  // The last `max_points` feet of track `id` in the raw left image (bottom centre of its box).
  std::vector<cv::Point2d> Trail(int id, size_t max_points = 15) const;
  // Every position of every track in the tracking frame, by id.
  const std::map<int, std::vector<cv::Point2d>>& positions() const { return positions_; }
  bool confirmed(int id) const { return confirmed_.count(id) > 0; }
  bool world_frame() const { return world_; }
  int track_count() const { return static_cast<int>(positions_.size()); }
  int confirmed_count() const { return static_cast<int>(confirmed_.size()); }

 private:
  std::map<int, std::vector<cv::Point2d>> feet_, positions_;
  std::map<int, bool> confirmed_;
  bool world_ = false;
};

// A colour of its own per track id (BGR), the same in every picture of a run.
cv::Scalar TrackColour(int id);

// Every track on the ground, seen from above (x right, z ahead, metres; the camera at the
// bottom when in the ground frame): a line per track in its colour, confirmed tracks thick,
// tentative-only ones thin and grey, the id at the end, a 1 m grid.
cv::Mat DrawBirdsEye(const TrackHistory& history, int size_px = 800);

}  // namespace stereoped::reports
