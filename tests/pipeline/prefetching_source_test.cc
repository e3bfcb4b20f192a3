// Reading ahead on a second thread changes nothing the caller sees: the same frames, skips, end
// and errors in the same order, rewinding works, and it can be dropped mid-stream.

#include "pipeline/prefetching_source.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/frame_source.h"
#include "tests/support/test_data.h"

namespace stereoped::pipeline {
namespace {
using common::FrameInfo;
using common::FrameSource;
using common::SourceStatus;
using common::StereoImages;
using io::OpenSequence;

// Frames 0..n-1 whose pixels hold the index; `skip_at` is skipped, `throw_at` throws.
class ScriptedSource final : public FrameSource {
 public:
  ScriptedSource(int n, int skip_at, int throw_at)
      : n_(n), skip_at_(skip_at), throw_at_(throw_at) {}
  std::string Describe() const override { return "scripted, " + std::to_string(n_) + " frames"; }
  int size() const override { return n_; }
  std::string CalibrationHint() const override { return "calib.txt"; }
  bool Rewind() override {
    next_ = 0;
    return true;
  }
  SourceStatus Next(FrameInfo* frame, StereoImages* images, std::string* reason) override {
    if (next_ >= n_) return SourceStatus::kEnd;
    const int i = next_++;
    if (i == throw_at_) throw std::runtime_error("frame " + std::to_string(i) + " broke");
    frame->index = i;
    frame->name = "frame" + std::to_string(i);
    if (i == skip_at_) {
      *reason = "frame " + std::to_string(i) + " is unreadable";
      return SourceStatus::kSkip;
    }
    images->left = cv::Mat(4, 6, CV_8UC3, cv::Scalar::all(i));
    images->right = cv::Mat(4, 6, CV_8UC3, cv::Scalar::all(100 + i));
    return SourceStatus::kFrame;
  }

 private:
  int n_, skip_at_, throw_at_;
  int next_ = 0;
};

// What a caller sees, as text: one entry per Next() until the end or an exception.
std::vector<std::string> Drain(FrameSource& source) {
  std::vector<std::string> seen;
  for (;;) {
    FrameInfo frame;
    StereoImages images;
    std::string reason;
    SourceStatus status;
    try {
      status = source.Next(&frame, &images, &reason);
    } catch (const std::exception& e) {
      seen.push_back(std::string("error: ") + e.what());
      return seen;
    }
    if (status == SourceStatus::kEnd) {
      seen.push_back("end");
      return seen;
    }
    if (status == SourceStatus::kSkip) {
      seen.push_back(frame.name + " skipped: " + reason);
      continue;
    }
    seen.push_back(frame.name + " " + std::to_string(images.left.at<cv::Vec3b>(3, 5)[0]) + "/" +
                   std::to_string(images.right.at<cv::Vec3b>(0, 0)[2]));
  }
}

TEST(PrefetchingSource, SameFramesSkipsAndEndAsTheInnerSource) {
  for (const int depth : {1, 2, 5}) {
    ScriptedSource direct(12, 4, -1);
    const std::unique_ptr<FrameSource> ahead =
        Prefetch(std::make_unique<ScriptedSource>(12, 4, -1), depth);
    const std::vector<std::string> expected = Drain(direct);
    ASSERT_EQ(expected.size(), 13u);  // 11 frames, 1 skip, the end
    EXPECT_EQ(Drain(*ahead), expected) << "depth " << depth;
    // After the end it stays at the end.
    FrameInfo frame;
    StereoImages images;
    std::string reason;
    EXPECT_EQ(ahead->Next(&frame, &images, &reason), SourceStatus::kEnd);
    EXPECT_EQ(ahead->Describe(), direct.Describe());
    EXPECT_EQ(ahead->size(), 12);
    EXPECT_EQ(ahead->CalibrationHint(), "calib.txt");
  }
}

TEST(PrefetchingSource, AnErrorArrivesWhereTheInnerSourceThrewIt) {
  ScriptedSource direct(10, -1, 6);
  const std::unique_ptr<FrameSource> ahead = Prefetch(std::make_unique<ScriptedSource>(10, -1, 6));
  const std::vector<std::string> seen = Drain(*ahead);
  EXPECT_EQ(seen, Drain(direct));
  ASSERT_EQ(seen.size(), 7u);
  EXPECT_EQ(seen.back(), "error: frame 6 broke");
}

TEST(PrefetchingSource, RewindStartsOverWithTheSameFrames) {
  const std::unique_ptr<FrameSource> ahead = Prefetch(std::make_unique<ScriptedSource>(7, 2, -1));
  const std::vector<std::string> first = Drain(*ahead);
  ASSERT_TRUE(ahead->Rewind());
  EXPECT_EQ(Drain(*ahead), first);
  // Rewinding mid-stream (frames already read ahead) starts over too.
  ASSERT_TRUE(ahead->Rewind());
  FrameInfo frame;
  StereoImages images;
  std::string reason;
  ASSERT_EQ(ahead->Next(&frame, &images, &reason), SourceStatus::kFrame);
  ASSERT_TRUE(ahead->Rewind());
  EXPECT_EQ(Drain(*ahead), first);
}

TEST(PrefetchingSource, DroppedMidStreamWithoutHanging) {
  // The worker is blocked on a full queue when the source goes away.
  const std::unique_ptr<FrameSource> ahead =
      Prefetch(std::make_unique<ScriptedSource>(1000, -1, -1), 2);
  FrameInfo frame;
  StereoImages images;
  std::string reason;
  ASSERT_EQ(ahead->Next(&frame, &images, &reason), SourceStatus::kFrame);
  EXPECT_EQ(frame.index, 0);
}

TEST(PrefetchingSource, RealFolderGivesBitIdenticalPairs) {
  STEREOPED_REQUIRE_DATA("eth_bahnhof/stereo_pairs");
  const std::string dir = stereoped::testing::DataPath("eth_bahnhof/stereo_pairs");
  const std::unique_ptr<FrameSource> direct = OpenSequence(dir, 0, 3);
  const std::unique_ptr<FrameSource> ahead = Prefetch(OpenSequence(dir, 0, 3));
  for (int i = 0;; ++i) {
    FrameInfo fa, fb;
    StereoImages a, b;
    std::string ra, rb;
    const SourceStatus sa = direct->Next(&fa, &a, &ra);
    ASSERT_EQ(ahead->Next(&fb, &b, &rb), sa) << "frame " << i;
    if (sa == SourceStatus::kEnd) {
      EXPECT_EQ(i, 4);
      break;
    }
    EXPECT_EQ(fa.name, fb.name);
    EXPECT_LT(fa.read_ms, 0) << "only the reader thread times its reading";
    EXPECT_GT(fb.read_ms, 0);
    EXPECT_EQ(cv::norm(a.left, b.left, cv::NORM_INF), 0) << fa.name;
    EXPECT_EQ(cv::norm(a.right, b.right, cv::NORM_INF), 0) << fa.name;
  }
}

TEST(PrefetchingSource, RejectsNoSourceAndABadDepth) {
  EXPECT_THROW(Prefetch(nullptr), std::invalid_argument);
  EXPECT_THROW(Prefetch(std::make_unique<ScriptedSource>(1, -1, -1), 0), std::invalid_argument);
}

}  // namespace
}  // namespace stereoped::pipeline
