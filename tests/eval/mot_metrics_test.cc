// The tracking figures on hand-made tracks whose counts are known: linking of annotations,
// identity switches, fragmentations, ignore people, MOTA and IDF1.

#include "eval/mot_metrics.h"

#include <gtest/gtest.h>

#include <vector>

namespace stereoped::eval {
namespace {

TrackFrame Frame(const std::string& name, std::vector<TrackBox> boxes) { return {name, boxes}; }

cv::Rect2d Person(double x) { return {x, 100, 40, 100}; }  // 100 px tall

TEST(MotMetrics, LinksAnnotationsFrameToFrame) {
  const std::vector<TrackFrame> a = {
      Frame("f0", {{Person(0)}, {Person(200)}}), Frame("f1", {{Person(205)}, {Person(4)}}),
      Frame("f2", {{Person(8)}}), Frame("f3", {{Person(212)}})};  // 200 gone in f2
  const std::vector<TrackFrame> l = LinkAnnotations(a, 0.3);
  EXPECT_EQ(l[1].boxes[1].id, l[0].boxes[0].id);  // x 0 -> 4
  EXPECT_EQ(l[1].boxes[0].id, l[0].boxes[1].id);  // x 200 -> 205
  EXPECT_EQ(l[2].boxes[0].id, l[0].boxes[0].id);
  EXPECT_NE(l[3].boxes[0].id, l[0].boxes[1].id);  // a gap: a new person
}

// Two people over 4 frames. The tracker gives A the ids 1, 1, 3, 3 (one switch) and misses B in
// frame 2 (one fragmentation); one false positive in frame 3; a 30 px person is ignore, and
// the track box on it is neither a match nor a false positive.
TEST(MotMetrics, CountsSwitchesFragmentationsAndIgnores) {
  std::vector<TrackFrame> truth, hyp;
  for (int f = 0; f < 4; ++f) {
    const std::string n = "f" + std::to_string(f);
    truth.push_back(Frame(
        n, {{Person(10 * f), 1}, {Person(300 + 10 * f), 2}, {cv::Rect2d(500, 10, 12, 30), 3}}));
    std::vector<TrackBox> h = {{Person(10 * f + 2), f < 2 ? 1 : 3},
                               {cv::Rect2d(500, 10, 12, 30), 9}};
    if (f != 2) h.push_back({Person(300 + 10 * f + 1), 2});
    if (f == 3) h.push_back({Person(600), 7});
    hyp.push_back(Frame(n, h));
  }
  const MotResult r = EvaluateTracks(truth, hyp, MotOptions{});
  EXPECT_EQ(r.frames, 4);
  EXPECT_EQ(r.ground_truth, 8);
  EXPECT_EQ(r.matches, 7);
  EXPECT_EQ(r.misses, 1);
  EXPECT_EQ(r.false_positives, 1);
  EXPECT_EQ(r.id_switches, 1);
  EXPECT_EQ(r.fragmentations, 1);
  EXPECT_EQ(r.hypotheses, 8);  // the box on the ignore person is not counted
  EXPECT_NEAR(r.mota, 1.0 - 3.0 / 8.0, 1e-12);
  // IDF1: person 1 <-> track 1 (2 frames) or 3 (2), person 2 <-> track 2 (3): IDTP 5.
  EXPECT_EQ(r.idtp, 5);
  EXPECT_EQ(r.idfn, 3);
  EXPECT_EQ(r.idfp, 3);
  EXPECT_NEAR(r.idf1, 10.0 / 16.0, 1e-12);
  EXPECT_EQ(r.people, 2);
}

TEST(MotMetrics, PerfectTracksAndErrors) {
  std::vector<TrackFrame> truth, hyp;
  for (int f = 0; f < 3; ++f) {
    truth.push_back(Frame("f" + std::to_string(f), {{Person(5 * f), 4}}));
    hyp.push_back(Frame("f" + std::to_string(f), {{Person(5 * f), 11}}));
  }
  const MotResult r = EvaluateTracks(truth, hyp, MotOptions{});
  EXPECT_DOUBLE_EQ(r.mota, 1.0);
  EXPECT_DOUBLE_EQ(r.idf1, 1.0);
  EXPECT_DOUBLE_EQ(r.motp, 1.0);
  EXPECT_THROW(EvaluateTracks(truth, {Frame("other", {})}, MotOptions{}), std::invalid_argument);
  MotOptions bad;
  bad.match_iou = 0;
  EXPECT_THROW(EvaluateTracks(truth, hyp, bad), std::invalid_argument);
}

}  // namespace
}  // namespace stereoped::eval
