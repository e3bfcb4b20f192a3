#include "groundplane/structure_labeler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/groundplane/synthetic_scene.h"

namespace stereoped::groundplane {
namespace {

using stereoped::testing::GroundFrame;
using stereoped::testing::RenderCloud;
using stereoped::testing::SyntheticScene;

// The label of the sampled pixel that sees the ground-frame point (x, h, z).
StructureLabel LabelAt(const StructureLabelingResult& r, const SyntheticScene& s, double x,
                       double h, double z) {
  const Eigen::Vector3d p = GroundFrame(s.plane).ToCamera(x, h, z);
  const int u = static_cast<int>(std::lround(s.f_px * p.x() / p.z() + s.cx)) / r.stride;
  const int v = static_cast<int>(std::lround(s.f_px * p.y() / p.z() + s.cy)) / r.stride;
  EXPECT_TRUE(u >= 0 && v >= 0 && u < r.pixel_labels.cols && v < r.pixel_labels.rows)
      << "(" << x << ", " << h << ", " << z << ") is outside the image";
  if (u < 0 || v < 0 || u >= r.pixel_labels.cols || v >= r.pixel_labels.rows) {
    return StructureLabel::kUnknown;
  }
  return static_cast<StructureLabel>(r.pixel_labels.at<uchar>(v, u));
}

TEST(StructureLabeler, WallAwningAndPeople) {
  SyntheticScene s;
  s.plane = GroundPlane::FromHeightPitchRoll(1.0, 3.0, 0.0);
  s.verticals = {
      {-4, 5, -4, 15, 0, 6},        // building wall on the left (side-on)
      {-3.4, 8, -2.9, 8, 0, 1.75},  // a person walking 0.6 m beside the wall
      {1.0, 7, 1.5, 7, 0, 1.8},     // a person under an awning
      {-0.5, 6, 0.0, 6, 0, 1.7},    // a person in the open
  };
  s.plates = {{0.5, 6.5, 2.0, 8.0, 2.8}};  // awning over the second person
  s.depth_noise_per_m2 = 0.0005;
  const StructureLabeler labeler{StructureLabelerOptions{}};
  const StructureLabelingResult r = labeler.Label({RenderCloud(s), s.f_px, s.plane});
  ASSERT_TRUE(r.success);
  EXPECT_EQ(LabelAt(r, s, -4.0, 1.0, 12.0), StructureLabel::kElevated) << "wall";
  EXPECT_EQ(LabelAt(r, s, -4.0, 0.8, 9.0), StructureLabel::kElevated) << "wall, nearer";
  EXPECT_EQ(LabelAt(r, s, -4.0, 4.0, 12.0), StructureLabel::kElevated) << "wall, high up";
  EXPECT_EQ(LabelAt(r, s, -3.15, 1.2, 8.0), StructureLabel::kObject) << "person beside the wall";
  EXPECT_EQ(LabelAt(r, s, 1.25, 1.2, 7.0), StructureLabel::kObject) << "person under the awning";
  EXPECT_EQ(LabelAt(r, s, -0.25, 1.0, 6.0), StructureLabel::kObject) << "person in the open";
  EXPECT_EQ(LabelAt(r, s, 0.0, 0.0, 3.0), StructureLabel::kGround) << "ground";
  EXPECT_EQ(LabelAt(r, s, 2.5, 0.0, 4.0), StructureLabel::kGround) << "ground";
  EXPECT_EQ(LabelAt(r, s, 1.25, 2.8, 6.6), StructureLabel::kElevated) << "awning";
  // The object points are the people: every one lies on a person's footprint, none on the wall
  // or the awning, and each person gives points. Tolerance: the depth noise (3 sigma = 3 k z^2,
  // 0.1 m at 8 m) plus one labelling cell (0.1 m).
  ASSERT_GT(r.object_points.size(), 500u);
  const GroundFrame g(s.plane);
  std::vector<int> per_person(3, 0);
  int stray = 0;
  for (const ObjectPoint& p : r.object_points) {
    const Eigen::Vector3d q = g.FromCamera(p.point.cast<double>());
    int owner = -1;
    for (int k = 0; k < 3; ++k) {
      const auto& person = s.verticals[k + 1];
      const double tol = 3 * s.depth_noise_per_m2 * person.z1 * person.z1 + 0.1;
      if (q.x() > person.x1 - tol && q.x() < person.x2 + tol && std::abs(q.z() - person.z1) < tol &&
          q.y() < person.top_m + tol) {
        owner = k;
      }
    }
    if (owner < 0) {
      ++stray;
      continue;
    }
    ++per_person[owner];
  }
  // Measured: 13 of 3105 stray points, all where the wall ends at 15 m (depth noise 0.11 m
  // there pushes its last points into a cell of their own, too thin to show the elevated band).
  EXPECT_LT(stray, 0.01 * r.object_points.size()) << stray << " object points on no person";
  for (int k = 0; k < 3; ++k) EXPECT_GT(per_person[k], 50) << "person " << k;
}

// The pipeline labels every frame into the same result: what the previous, busier frame left
// there must not show through.
TEST(StructureLabeler, LabellingIntoAReusedResultEqualsAFreshOne) {
  SyntheticScene busy;
  busy.plane = GroundPlane::FromHeightPitchRoll(1.2, 4.0, 2.0);
  busy.verticals = {{-4, 4, -4, 15, 0, 6}, {0, 6, 0.5, 6, 0, 1.8}, {2, 5, 2.4, 5, 0, 1.7}};
  SyntheticScene open;
  open.plane = GroundPlane::FromHeightPitchRoll(1.0, 2.0, 0.0);
  open.verticals = {{-1, 8, -0.5, 8, 0, 1.75}};
  StructureLabeler labeler{StructureLabelerOptions{}};
  StructureLabelingResult reused;
  labeler.Label({RenderCloud(busy), busy.f_px, busy.plane}, &reused);
  ASSERT_TRUE(reused.success);
  const size_t busy_points = reused.object_points.size();
  const cv::Mat open_cloud = RenderCloud(open);
  labeler.Label({open_cloud, open.f_px, open.plane}, &reused);
  const StructureLabelingResult fresh = labeler.Label({open_cloud, open.f_px, open.plane});
  ASSERT_TRUE(fresh.success);
  EXPECT_EQ(cv::norm(reused.pixel_labels, fresh.pixel_labels, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(reused.cell_labels, fresh.cell_labels, cv::NORM_INF), 0.0);
  EXPECT_EQ(reused.object_cells, fresh.object_cells);
  EXPECT_EQ(reused.elevated_cells, fresh.elevated_cells);
  ASSERT_EQ(reused.object_points.size(), fresh.object_points.size());
  EXPECT_LT(fresh.object_points.size(), busy_points) << "one person instead of two";
  for (size_t i = 0; i < fresh.object_points.size(); ++i) {
    EXPECT_EQ(reused.object_points[i].u, fresh.object_points[i].u);
    EXPECT_EQ(reused.object_points[i].v, fresh.object_points[i].v);
  }
  // An empty cloud afterwards leaves nothing of the frame before.
  labeler.Label({cv::Mat(48, 64, CV_32FC3, cv::Scalar(0, 0, 0)), 500, GroundPlane{}}, &reused);
  EXPECT_FALSE(reused.success);
  EXPECT_TRUE(reused.object_points.empty());
  EXPECT_EQ(reused.object_cells, 0);
}

TEST(StructureLabeler, EmptyCloudIsAFailedResult) {
  const StructureLabeler labeler{StructureLabelerOptions{}};
  const StructureLabelingResult r =
      labeler.Label({cv::Mat(48, 64, CV_32FC3, cv::Scalar(0, 0, 0)), 500, GroundPlane{}});
  EXPECT_FALSE(r.success);
  EXPECT_TRUE(r.object_points.empty());
}

TEST(StructureLabelerOptions, BandsMustBeOrdered) {
  StructureLabelerOptions o;
  o.free_space_max_m = 1.0;
  EXPECT_THROW(o.Check(), std::invalid_argument);
}

}  // namespace
}  // namespace stereoped::groundplane
