#pragma once
// One Bahnhof frame through the default stereo front-end, computed once: the input of the
// ground-plane and detector benchmarks.

#include <opencv2/core.hpp>

#include "benchmarks/bench_data.h"
#include "io/image_file.h"
#include "io/rig_io.h"
#include "stereo/depth_projector.h"
#include "stereo/disparity_estimator.h"
#include "stereo/matcher_resolution.h"
#include "stereo/rectifier.h"

namespace stereoped::bench {

struct BahnhofDepth {
  stereo::RectifiedGeometry geometry;
  cv::Mat depth_m;
  cv::Mat points;
  double disparity_at_1m_px = 0.0;  // the matcher's, for the ground estimator
};

inline const BahnhofDepth& BahnhofDepthFrame3() {
  static const BahnhofDepth frame = [] {
    cv::setNumThreads(1);
    calib::StereoRig rig = io::ReadStereoRig(DataPath(kBahnhofCalib));
    rig.image_size = cv::Size(640, 480);
    const stereo::Rectifier rectifier(rig, stereo::RectifierOptions{});
    const stereo::RectifiedPair pair =
        rectifier.Rectify(io::ReadImage(BahnhofImage(3, 0), io::ImageMode::kGray),
                          io::ReadImage(BahnhofImage(3, 1), io::ImageMode::kGray));
    const stereo::DisparityEstimator matcher(stereo::DisparityOptions{}, rectifier.geometry());
    const cv::Mat disparity = matcher.Compute(pair.left, pair.right).disparity_px;
    const stereo::DepthResult depth =
        stereo::DepthProjector(rectifier.geometry(), stereo::DepthOptions{}).Project(disparity);
    return BahnhofDepth{rectifier.geometry(), depth.depth_m, depth.points,
                        stereo::DisparityAt1mPx(matcher.options(), rectifier.geometry())};
  }();
  return frame;
}

}  // namespace stereoped::bench
