// The depth upper-body detector on rendered people: where the box goes, which template of a
// distance bank is used, non-maximum suppression, and the window helpers. A deliberately wrong
// detector (a sign flipped in the window offset, a distance bank that always takes its first
// template) fails here.

#include "detector/upper_body_detector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "detector/depth_window.h"
#include "detector/roi_extractor.h"
#include "tests/detector/vga_camera.h"

namespace stereoped::detector {
namespace {

constexpr double kF = 500.0, kCx = 320.0, kCy = 240.0, kCameraHeight = 1.0;
groundplane::GroundPlane Level() {
  return groundplane::GroundPlane::FromHeightPitchRoll(kCameraHeight, 0, 0);
}

// A person's front as a depth silhouette: a round head (0.22 m), a neck, shoulders 0.46 m wide
// and a body down to the ground, all at depth z, standing at lateral x (metres), `height` tall.
// Background: no depth. Returns the head top's image point.
cv::Point2d RenderPerson(cv::Mat* depth, double x, double z, double height = 1.75) {
  const auto u = [&](double X) { return kCx + kF * X / z; };
  const auto v = [&](double h) {
    return kCy + kF * (kCameraHeight - h) / z;
  };  // height above ground
  const float d = static_cast<float>(z);
  const double head_r = 0.11;
  const cv::Point head(static_cast<int>(std::lround(u(x))),
                       static_cast<int>(std::lround(v(height - head_r))));
  cv::circle(*depth, head, static_cast<int>(std::lround(kF * head_r / z)), cv::Scalar(d),
             cv::FILLED);
  cv::rectangle(*depth, cv::Point(static_cast<int>(u(x - 0.06)), static_cast<int>(v(height - 0.2))),
                cv::Point(static_cast<int>(u(x + 0.06)), static_cast<int>(v(height - 0.27))),
                cv::Scalar(d), cv::FILLED);
  // Shoulders and torso, then the legs.
  cv::rectangle(*depth,
                cv::Point(static_cast<int>(u(x - 0.23)), static_cast<int>(v(height - 0.27))),
                cv::Point(static_cast<int>(u(x + 0.23)), static_cast<int>(v(0.9))), cv::Scalar(d),
                cv::FILLED);
  cv::rectangle(*depth, cv::Point(static_cast<int>(u(x - 0.17)), static_cast<int>(v(0.9))),
                cv::Point(static_cast<int>(u(x + 0.17)), static_cast<int>(v(0.02))), cv::Scalar(d),
                cv::FILLED);
  return {u(x), v(height)};
}

// A template of the same rendered person, normalised as the detector normalises windows.
DepthTemplate TemplateOf(double z, const DepthWindowOptions& wo, int size = 150) {
  cv::Mat depth(480, 640, CV_32F, cv::Scalar(0));
  const cv::Point2d head = RenderPerson(&depth, 0.0, z);
  const double person_px = kF * 1.75 / z;
  const cv::Rect2d window = WindowForPerson(head.x, head.y, person_px, wo);
  DepthTemplate t;
  t.mean = NormalisedWindow(depth, window, size, wo);
  t.samples = 1;
  return t;
}

Roi RoiAround(double x, double z, double height = 1.75) {
  Roi roi;
  const double u = kCx + kF * x / z;
  const double top = kCy + kF * (kCameraHeight - height) / z, bottom = kCy + kF * kCameraHeight / z;
  const double w = kF * 0.6 / z;
  roi.box = cv::Rect2d(u - w / 2, top, w, bottom - top);
  roi.median_depth_m = z;
  roi.top_height_m = height;
  roi.ground_xz = Eigen::Vector2d(x, z);
  return roi;
}

TEST(UpperBodyDetector, FindsARenderedPersonWithTheBoxOnHim) {
  const DepthWindowOptions wo;
  TemplateBank bank;
  bank.kind = TemplateKind::kSingle;
  bank.templates.push_back(TemplateOf(6.0, wo));
  const UpperBodyDetector detector(bank, UpperBodyDetectorOptions{});
  for (const double x : {-1.0, 0.0, 1.2}) {
    cv::Mat depth(480, 640, CV_32F, cv::Scalar(0));
    const double z = 6.0;
    const cv::Point2d head = RenderPerson(&depth, x, z);
    const std::vector<Roi> rois = {RoiAround(x, z)};
    const DetectorResult r = detector.Detect({depth, &rois, Level(), VgaCamera()});
    ASSERT_EQ(r.detections.size(), 1u) << "x = " << x;
    const Detection& d = r.detections[0];
    const double side = kF * 1.75 / z / 3.0;  // the window is a third of the person
    // The window is centred on the head, its top above the head by head_top_fraction.
    EXPECT_NEAR(d.upper_body_box.x + d.upper_body_box.width / 2, head.x, 0.08 * side) << x;
    EXPECT_NEAR(d.upper_body_box.y + wo.head_top_fraction * d.upper_body_box.height, head.y,
                0.1 * side)
        << x;
    EXPECT_NEAR(d.upper_body_box.width, side, 0.12 * side);
    // The full body runs from the head top down to the ground under the person.
    EXPECT_NEAR(d.full_body_box.br().y, kCy + kF * kCameraHeight / z, 3.0) << x;
    EXPECT_NEAR(d.depth_m, z, 0.01);
    EXPECT_NEAR(d.ground_xz.x(), x, 0.05);
    // Not 0: the search steps (5 % of the window in position, 10 % in scale) and the ROI's box
    // height do not land exactly where the template was cut; a mismatched template reads > 0.3.
    EXPECT_LT(d.template_distance, 0.1);
    EXPECT_GT(d.score, 0.8);
  }
}

TEST(UpperBodyDetector, DistanceBankUsesTheTemplateOfTheWindowsDepth) {
  const DepthWindowOptions wo;
  TemplateBank bank;
  bank.kind = TemplateKind::kDistance;
  bank.range_edges_m = {0.0, 5.0, std::numeric_limits<double>::infinity()};
  // The near range's template is a person; the far range's a blank slab, which a far person does
  // not match. A bank that always took its first template would match far people perfectly.
  bank.templates.push_back(TemplateOf(4.0, wo));
  DepthTemplate slab;
  slab.mean = cv::Mat(150, 150, CV_32F, cv::Scalar(1.0f));
  slab.samples = 1;
  bank.templates.push_back(slab);
  ASSERT_NO_THROW(bank.Check("test"));
  UpperBodyDetectorOptions options;
  options.min_score = 0.0;
  const UpperBodyDetector detector(bank, options);
  cv::Mat near(480, 640, CV_32F, cv::Scalar(0)), far(480, 640, CV_32F, cv::Scalar(0));
  RenderPerson(&near, 0.0, 4.0);
  RenderPerson(&far, 0.0, 8.0);
  const std::vector<Roi> near_roi = {RoiAround(0.0, 4.0)}, far_roi = {RoiAround(0.0, 8.0)};
  const DetectorResult rn = detector.Detect({near, &near_roi, Level(), VgaCamera()});
  const DetectorResult rf = detector.Detect({far, &far_roi, Level(), VgaCamera()});
  ASSERT_FALSE(rn.detections.empty());
  ASSERT_FALSE(rf.detections.empty());
  EXPECT_EQ(rn.detections[0].template_index, 0);
  EXPECT_EQ(rf.detections[0].template_index, 1);
  EXPECT_LT(rn.detections[0].template_distance, 0.05);
  EXPECT_GT(rf.detections[0].template_distance, 5 * rn.detections[0].template_distance + 0.02)
      << "the far person is compared with the far template, which he does not match";
}

TEST(UpperBodyDetector, TwoPeopleGiveTwoDetectionsAndRoisBeyondRangeNone) {
  const DepthWindowOptions wo;
  TemplateBank bank;
  bank.templates.push_back(TemplateOf(6.0, wo));
  const UpperBodyDetector detector(bank, UpperBodyDetectorOptions{});
  cv::Mat depth(480, 640, CV_32F, cv::Scalar(0));
  RenderPerson(&depth, -1.0, 6.0);
  RenderPerson(&depth, 1.0, 6.0);
  const std::vector<Roi> rois = {RoiAround(-1.0, 6.0), RoiAround(1.0, 6.0)};
  const DetectorResult r = detector.Detect({depth, &rois, Level(), VgaCamera()});
  ASSERT_EQ(r.detections.size(), 2u);
  EXPECT_NE(r.detections[0].roi_index, r.detections[1].roi_index);
  // Beyond max_distance_m the ROI is left to the proposals.
  cv::Mat far(480, 640, CV_32F, cv::Scalar(0));
  RenderPerson(&far, 0.0, 16.0);
  const std::vector<Roi> far_roi = {RoiAround(0.0, 16.0)};
  EXPECT_TRUE(detector.Detect({far, &far_roi, Level(), VgaCamera()}).detections.empty());
}

TEST(SuppressNonMaxima, KeepsTheBestOfOverlappingBoxesAndAllSeparateOnes) {
  auto det = [](double x, double score) {
    Detection d;
    d.upper_body_box = cv::Rect2d(x, 100, 40, 40);
    d.score = score;
    return d;
  };
  // 0 and 1 overlap by IoU 0.6 (shift 10 of 40: 30*40 / (2*1600 - 1200)); 2 stands apart.
  const std::vector<Detection> kept =
      SuppressNonMaxima({det(0, 0.7), det(10, 0.9), det(200, 0.5)}, 0.3);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_DOUBLE_EQ(kept[0].score, 0.9);
  EXPECT_DOUBLE_EQ(kept[1].score, 0.5);
  // Below the overlap threshold both stay.
  EXPECT_EQ(SuppressNonMaxima({det(0, 0.7), det(30, 0.9)}, 0.3).size(), 2u);
  EXPECT_TRUE(SuppressNonMaxima({}, 0.3).empty());
  // Of two overlapping boxes with the same score the earlier one stays, in either order.
  Detection a = det(0, 0.8), b = det(5, 0.8);
  a.template_index = 1;
  b.template_index = 2;
  EXPECT_EQ(SuppressNonMaxima({a, b}, 0.3).at(0).template_index, 1);
  EXPECT_EQ(SuppressNonMaxima({b, a}, 0.3).at(0).template_index, 2);
}

// A detector's scratch and result reused after a busy frame give exactly what fresh ones give
// for a quieter frame, and nothing for an empty one.
TEST(UpperBodyDetector, ReusedScratchAndResultEqualFreshOnes) {
  const DepthWindowOptions wo;
  TemplateBank bank;
  bank.templates.push_back(TemplateOf(6.0, wo));
  const UpperBodyDetector detector(bank, UpperBodyDetectorOptions{});
  cv::Mat busy(480, 640, CV_32F, cv::Scalar(0));
  RenderPerson(&busy, -1.0, 6.0);
  RenderPerson(&busy, 1.0, 6.0);
  const std::vector<Roi> busy_rois = {RoiAround(-1.0, 6.0), RoiAround(1.0, 6.0)};
  cv::Mat quiet(480, 640, CV_32F, cv::Scalar(0));
  RenderPerson(&quiet, 0.3, 6.5);
  const std::vector<Roi> quiet_rois = {RoiAround(0.3, 6.5)};
  DetectorScratch scratch;
  DetectorResult reused;
  detector.Detect({busy, &busy_rois, Level(), VgaCamera()}, &scratch, &reused);
  ASSERT_EQ(reused.detections.size(), 2u);
  detector.Detect({quiet, &quiet_rois, Level(), VgaCamera()}, &scratch, &reused);
  const DetectorResult fresh = detector.Detect({quiet, &quiet_rois, Level(), VgaCamera()});
  ASSERT_EQ(fresh.detections.size(), 1u);
  ASSERT_EQ(reused.detections.size(), fresh.detections.size());
  EXPECT_EQ(reused.detections[0].upper_body_box, fresh.detections[0].upper_body_box);
  EXPECT_EQ(reused.detections[0].score, fresh.detections[0].score);
  EXPECT_EQ(reused.detections[0].template_index, fresh.detections[0].template_index);
  EXPECT_EQ(reused.windows_compared, fresh.windows_compared);
  EXPECT_EQ(reused.maxima, fresh.maxima);
  const std::vector<Roi> none;
  detector.Detect({quiet, &none, Level(), VgaCamera()}, &scratch, &reused);
  EXPECT_TRUE(reused.detections.empty());
  EXPECT_EQ(reused.windows_compared, 0);
  EXPECT_EQ(reused.maxima, 0);
}

TEST(DepthWindow, MedianIgnoresZerosAndTheWindowIsNormalisedWithinItsBand) {
  cv::Mat depth(100, 100, CV_32F, cv::Scalar(0));
  depth(cv::Rect(40, 40, 20, 20)).setTo(5.0f);
  depth(cv::Rect(40, 40, 5, 20)).setTo(5.4f);
  EXPECT_FLOAT_EQ(MedianNonZero(depth, cv::Rect(30, 30, 40, 40)), 5.0f) << "zeros are not depth";
  EXPECT_FLOAT_EQ(MedianNonZero(depth, cv::Rect(0, 0, 10, 10)), 0.0f);
  depth.at<float>(50, 50) = 9.0f;  // far outside the band around 5 m
  DepthWindowOptions wo;
  const cv::Rect2d window(30, 30, 40, 40);
  EXPECT_FLOAT_EQ(WindowCentreDepth(depth, window, wo), 5.0f);
  const cv::Mat x = NormalisedWindow(depth, window, 40, wo);
  ASSERT_EQ(x.rows, 40);
  EXPECT_FLOAT_EQ(x.at<float>(15, 15), 1.0f);           // 5 m / 5 m
  EXPECT_NEAR(x.at<float>(15, 11), 5.4f / 5.0f, 1e-6);  // in the band
  EXPECT_FLOAT_EQ(x.at<float>(20, 20), 0.0f) << "9 m is background";
  EXPECT_FLOAT_EQ(x.at<float>(2, 2), 0.0f);
  EXPECT_TRUE(NormalisedWindow(depth, cv::Rect2d(0, 0, 10, 10), 40, wo).empty())
      << "no centre depth";
}

TEST(UpperBodyDetector, EmptyRoiAndEmptyDepthGiveNoDetections) {
  TemplateBank bank;
  DepthTemplate t;
  t.mean = cv::Mat(150, 150, CV_32F, cv::Scalar(1.0f));
  bank.templates.push_back(t);
  const UpperBodyDetector detector(bank, UpperBodyDetectorOptions{});
  const std::vector<Roi> rois(1);  // a zero-sized ROI
  const cv::Mat depth(480, 640, CV_32F, cv::Scalar(0));
  EXPECT_TRUE(
      detector.Detect({depth, &rois, groundplane::GroundPlane{}, VgaCamera()}).detections.empty());
  EXPECT_TRUE(detector.Detect({cv::Mat(), &rois, groundplane::GroundPlane{}, VgaCamera()})
                  .detections.empty());
  std::vector<Roi> big(1);
  big[0].box = cv::Rect2d(100, 100, 80, 200);
  big[0].median_depth_m = 5;
  EXPECT_TRUE(
      detector.Detect({depth, &big, groundplane::GroundPlane{}, VgaCamera()}).detections.empty())
      << "no depth in the ROI";
}

}  // namespace
}  // namespace stereoped::detector
