#include "groundplane/ground_plane.h"

#include <gtest/gtest.h>

namespace stereoped::groundplane {
namespace {

TEST(GroundPlane, HeightPitchRollRoundTrip) {
  for (double pitch : {-20.0, -3.0, 0.0, 1.7, 15.0}) {
    for (double roll : {-20.0, 0.0, 0.5, 12.0}) {
      const GroundPlane p = GroundPlane::FromHeightPitchRoll(1.2, pitch, roll);
      EXPECT_NEAR(p.normal.norm(), 1.0, 1e-12);
      EXPECT_NEAR(p.pitch_deg(), pitch, 1e-9);
      EXPECT_NEAR(p.roll_deg(), roll, 1e-9);
      EXPECT_DOUBLE_EQ(p.camera_height_m(), 1.2);
      EXPECT_NEAR(p.HeightOf(Eigen::Vector3d::Zero()), 1.2, 1e-12);
    }
  }
}

TEST(GroundPlane, ReferenceBahnhofPlaneLooksDown) {
  const GroundPlane p =
      GroundPlane::FromNormalAndHeight(Eigen::Vector3d(0.00897, -0.99953, -0.02929), 0.964);
  EXPECT_NEAR(p.pitch_deg(), 1.68, 0.01);  // camera tilted down by 1.7 degrees
  EXPECT_NEAR(p.roll_deg(), 0.51, 0.01);
  // Under the camera the plane is 0.964 m down; 10 m ahead it is ~29 cm lower still, because
  // the camera looks down (so a point at y = 0.964 there lies below the ground).
  EXPECT_NEAR(p.HeightOf(Eigen::Vector3d(0, 0.964, 0)), 0.00045, 1e-4);
  EXPECT_NEAR(p.HeightOf(Eigen::Vector3d(0, 0.964, 10)), -0.2925, 1e-3);
  // Flipped normals are turned up.
  EXPECT_LT(GroundPlane::FromNormalAndHeight(Eigen::Vector3d(0, 2, 0), 1).normal.y(), 0);
}

TEST(GroundPlane, GroundCoordinatesFollowTheCameraAxes) {
  const GroundPlane p = GroundPlane::FromHeightPitchRoll(1.0, 10.0, 5.0);
  const Eigen::Vector2d ahead = p.GroundCoordinates(Eigen::Vector3d(0, 0, 5));
  EXPECT_GT(ahead.y(), 4.5);
  EXPECT_NEAR(ahead.x(), 0.0, 0.5);
  EXPECT_GT(p.GroundCoordinates(Eigen::Vector3d(2, 0, 5)).x(), 1.5);
}

TEST(GroundPlane, PointAtIsOnThePlaneAndInvertsGroundCoordinates) {
  const GroundPlane p = GroundPlane::FromHeightPitchRoll(1.3, 8.0, -4.0);
  Eigen::Vector3d ex, ez;
  p.Axes(&ex, &ez);
  EXPECT_NEAR(ex.dot(p.normal), 0.0, 1e-12);
  EXPECT_NEAR(ez.dot(p.normal), 0.0, 1e-12);
  EXPECT_NEAR(ex.dot(ez), 0.0, 1e-12);
  EXPECT_GT(ez.z(), 0.9) << "z is ahead";
  for (const Eigen::Vector2d& xz :
       {Eigen::Vector2d(0, 3), Eigen::Vector2d(-2.5, 11), Eigen::Vector2d(4, 0.5)}) {
    const Eigen::Vector3d q = p.PointAt(xz);
    EXPECT_NEAR(p.HeightOf(q), 0.0, 1e-12);
    EXPECT_NEAR((p.GroundCoordinates(q) - xz).norm(), 0.0, 1e-12);
    // A point above the plane has the ground coordinates of its foot.
    EXPECT_NEAR((p.GroundCoordinates(q + 1.7 * p.normal) - xz).norm(), 0.0, 1e-12);
  }
}

}  // namespace
}  // namespace stereoped::groundplane
