#include "io/pose_file.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "common/text_file.h"
#include "io/number_parsing.h"
#include "io/rig_io.h"

namespace stereoped::io {

std::optional<cv::Matx44d> PoseFile::PoseOf(const common::FrameInfo& frame) const {
  if (!timed) {
    if (frame.index < 0 || frame.index >= static_cast<int>(poses.size())) return std::nullopt;
    return poses[frame.index];
  }
  if (times.empty()) return std::nullopt;
  const auto it = std::lower_bound(times.begin(), times.end(), frame.timestamp_s);
  size_t best = it == times.end() ? times.size() - 1 : static_cast<size_t>(it - times.begin());
  if (best > 0 &&
      std::abs(times[best - 1] - frame.timestamp_s) < std::abs(times[best] - frame.timestamp_s)) {
    --best;
  }
  if (std::abs(times[best] - frame.timestamp_s) > max_gap_s) return std::nullopt;
  return poses[best];
}

PoseFile ReadPoseFile(const std::string& path) {
  const std::string text = common::ReadTextFile(path);
  PoseFile f;
  f.path = path;
  std::istringstream in(text);
  std::string line;
  size_t count = 0;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::string where = path + ":" + std::to_string(number);
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream words(line);
    std::vector<double> v;
    std::string word;
    while (words >> word) {
      double x = 0;
      if (!ParseFiniteNumber(word, &x)) {
        throw std::invalid_argument(where + ": '" + word + "' is not a finite number");
      }
      v.push_back(x);
    }
    if (count == 0) {
      if (v.size() != 12 && v.size() != 8) {
        throw std::invalid_argument(
            where + ": " + std::to_string(v.size()) +
            " values; a pose file holds KITTI's 12 (a 3x4 world_from_camera per frame) or "
            "TUM's 8 (timestamp tx ty tz qx qy qz qw) per line");
      }
      count = v.size();
      f.timed = count == 8;
    } else if (v.size() != count) {
      throw std::invalid_argument(where + ": " + std::to_string(v.size()) + " values, the file's " +
                                  "first pose has " + std::to_string(count));
    }
    cv::Matx44d T = cv::Matx44d::eye();
    if (!f.timed) {
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 4; ++c) T(r, c) = v[r * 4 + c];
      }
    } else {
      const double n = std::sqrt(v[4] * v[4] + v[5] * v[5] + v[6] * v[6] + v[7] * v[7]);
      if (!(n > 1e-9)) throw std::invalid_argument(where + ": the quaternion has length 0");
      const double x = v[4] / n, y = v[5] / n, z = v[6] / n, w = v[7] / n;
      const cv::Matx33d R(1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
                          2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
                          2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y));
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) T(r, c) = R(r, c);
        T(r, 3) = v[1 + r];
      }
      if (!f.times.empty() && !(v[0] > f.times.back())) {
        throw std::invalid_argument(where + ": timestamps must increase");
      }
      f.times.push_back(v[0]);
    }
    f.poses.push_back(T);
  }
  if (f.poses.empty()) throw std::invalid_argument(path + ": no pose in the file");
  return f;
}

namespace {

class PosedSource : public common::FrameSource {
 public:
  PosedSource(std::unique_ptr<common::FrameSource> inner, PoseFile poses)
      : inner_(std::move(inner)), poses_(std::move(poses)) {}
  std::string Describe() const override { return inner_->Describe() + ", poses " + poses_.path; }
  common::SourceStatus Next(common::FrameInfo* frame, common::StereoImages* images,
                            std::string* reason) override {
    const common::SourceStatus s = inner_->Next(frame, images, reason);
    if (s == common::SourceStatus::kFrame) frame->world_from_camera = poses_.PoseOf(*frame);
    return s;
  }
  bool Rewind() override { return inner_->Rewind(); }
  int size() const override { return inner_->size(); }
  std::string CalibrationHint() const override { return inner_->CalibrationHint(); }

 private:
  std::unique_ptr<common::FrameSource> inner_;
  PoseFile poses_;
};

}  // namespace

std::unique_ptr<common::FrameSource> WithPoses(std::unique_ptr<common::FrameSource> inner,
                                               PoseFile poses) {
  return std::make_unique<PosedSource>(std::move(inner), std::move(poses));
}

}  // namespace stereoped::io
