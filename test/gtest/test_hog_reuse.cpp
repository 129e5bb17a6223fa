// HOG results reused for windows whose picture has not changed (person_detector.yaml
// hog_reuse), on a real Kinect frame (PCL's five_people.pcd, BSD-3-Clause; see
// /work/shared/data/README.md) with the shipped configuration.
#include <gtest/gtest.h>

#include <string>

#include "image_noise.h"
#include "pcd_frame.h"
#include "shipped_config.h"
#include "pdt/core/hog_reuse.h"
#include "pdt/core/person_detector.h"

namespace {

using pdt_test::noisy;

// The middle one of the five people (0.12, 0.16, 2.88 m): about 310 px from head to feet.
// HOG scores it 0.36, near the thresholds.
pdt::PersonWindow middlePerson() { return {342.0f, 114.0f, 424.0f}; }

// A window centred between the second (u 189 px) and the middle person (u 342 px): HOG
// scores it -2.0, far below every threshold (a clear verdict, hog_reuse/min_margin).
pdt::PersonWindow between() { return {250.0f, 40.0f, 300.0f}; }

pdt::PersonWindow shifted(pdt::PersonWindow w, float du) {
  w.u += du;
  return w;
}

class HogReuseTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string path = pdt_test::sharedDataDir() + "/real/five_people.pcd";
    if (!pdt_test::loadPcdFrame(path, frame_)) PDT_REQUIRE_SHARED_DATA(path + " not found");
    ASSERT_GT(params_.hog_reuse.max_grey_step, 0.0) << "the shipped config reuses windows";
  }
  pdt_test::PcdFrame frame_;
  const pdt::PersonDetectorParams params_ = pdt_test::shippedConfig().detector;
  const pdt::HogClassifier hog_{params_.hog};
};

// Something standing still: the same picture up to camera noise, the blob's window a pixel
// off. HOG runs once; the next frames get its result, the window it scored included.
TEST_F(HogReuseTest, AnUnchangedWindowGetsTheResultHogGaveIt) {
  pdt::HogReuse reuse(params_.hog_reuse, pdt::hogDecisionThresholds(params_));
  reuse.beginFrame(10.0);
  const auto first = reuse.classify(hog_, noisy(frame_.bgr, 2.0, 1), between(), false);
  ASSERT_TRUE(first.has_value());
  for (int f = 1; f <= 3; ++f) {
    reuse.beginFrame(10.0 + f / 15.0);
    const auto again =
        reuse.classify(hog_, noisy(frame_.bgr, 2.0, 1 + f), shifted(between(), 1.0f), false);
    ASSERT_TRUE(again.has_value());
    EXPECT_EQ(again->score, first->score);
    EXPECT_EQ(again->rect, first->rect);
    EXPECT_EQ(again->person, first->person);
  }
  EXPECT_EQ(reuse.stats().windows_scored, 1u);
  EXPECT_EQ(reuse.stats().windows_reused, 3u);
}

// Anything that could change HOG's answer scores the window again: a changed picture, a
// window that moved by more than max_window_shift, the seated model asked too, a result
// older than max_age, a stream that went back; and nothing is reused when it is off.
TEST_F(HogReuseTest, AChangedPictureWindowOrAnOldResultIsScoredAgain) {
  const pdt::HogReuseParams& p = params_.hog_reuse;
  pdt::HogReuse reuse(p, pdt::hogDecisionThresholds(params_));
  const pdt::PersonWindow w = between();
  double t = 5.0;
  const auto frame = [&](const cv::Mat& bgr, const pdt::PersonWindow& win, double stamp,
                         bool seated = false) {
    reuse.beginFrame(stamp);
    reuse.classify(hog_, bgr, win, seated);
    return reuse.stats();
  };
  frame(frame_.bgr, w, t);
  // An arm raised in the window: a 24x24 px patch 30 grey levels brighter.
  cv::Mat arm = frame_.bgr.clone();
  arm(cv::Rect(240, 150, 24, 24)) += cv::Scalar::all(30);
  EXPECT_EQ(frame(arm, w, t += 0.1).windows_scored, 2u);
  const float body = w.v_bottom - w.v_top;
  const pdt::PersonWindow moved = shifted(w, 2.0f * p.max_window_shift * body);
  EXPECT_EQ(frame(arm, moved, t += 0.1).windows_scored, 3u);
  EXPECT_EQ(frame(arm, moved, t += 0.1).windows_reused, 1u);  // unchanged: reused
  EXPECT_EQ(frame(arm, moved, t += 0.1, true).windows_scored, 4u);
  EXPECT_EQ(frame(arm, moved, t + p.max_age + 0.01, true).windows_scored, 5u);  // too old
  EXPECT_EQ(frame(arm, moved, t - 1.0, true).windows_scored, 6u);  // stamps went back
  EXPECT_EQ(reuse.stats().windows_reused, 1u);

  pdt::HogReuseParams off = p;
  off.max_grey_step = 0.0;
  pdt::HogReuse never(off, pdt::hogDecisionThresholds(params_));
  for (int f = 0; f < 3; ++f) {
    never.beginFrame(f / 15.0);
    never.classify(hog_, frame_.bgr, w, false);
  }
  EXPECT_EQ(never.stats().windows_scored, 3u);
  EXPECT_EQ(never.stats().windows_reused, 0u);
}

// A verdict near a threshold is a sample of the window's jitter: it is scored every frame.
TEST_F(HogReuseTest, AScoreNearAThresholdIsScoredEveryFrame) {
  pdt::HogReuse probe(params_.hog_reuse, {});
  probe.beginFrame(0.0);
  const auto hit = probe.classify(hog_, frame_.bgr, middlePerson(), false);
  ASSERT_TRUE(hit.has_value());
  const double m = params_.hog_reuse.min_margin;
  for (const double threshold : {hit->score - 0.5 * m, hit->score + 0.5 * m}) {
    pdt::HogReuse reuse(params_.hog_reuse, {threshold});
    for (int f = 0; f < 3; ++f) {
      reuse.beginFrame(f / 15.0);
      reuse.classify(hog_, frame_.bgr, middlePerson(), false);
    }
    EXPECT_EQ(reuse.stats().windows_scored, 3u);
    EXPECT_EQ(reuse.stats().windows_reused, 0u);
  }
}

// The picture test itself: noise is not a change, a hand of 16 px (20 levels) is.
TEST_F(HogReuseTest, CameraNoiseIsTheSameWindowPictureAHandIsNot) {
  const double max_step = params_.hog_reuse.max_grey_step;
  const pdt::PersonWindow w = between();
  const cv::Mat before = hog_.expectedThumbnail(noisy(frame_.bgr, 3.0, 7), w);
  ASSERT_FALSE(before.empty());
  const auto step = [&](const cv::Mat& bgr) {
    return cv::norm(before, hog_.expectedThumbnail(bgr, w), cv::NORM_INF);
  };
  EXPECT_LE(step(noisy(frame_.bgr, 3.0, 8)), max_step);
  cv::Mat hand = frame_.bgr.clone();
  hand(cv::Rect(245, 170, 16, 16)) += cv::Scalar::all(20);
  EXPECT_GT(step(hand), max_step);
}

// The whole detector on a frame seen again (a real bag repeats each frame): the same
// people, with the clear verdicts reused.
TEST_F(HogReuseTest, TheDetectorFindsTheSamePeopleInARepeatedFrame) {
  pdt::PersonDetector det(params_);
  const auto mount = pdt_test::shippedConfig().camera.mounting();
  const auto first = det.detect(frame_.bgr, frame_.depth, pdt::CameraIntrinsics{}, mount,
                                1, 1.0);
  const pdt::HogReuseStats after_first = det.hogReuseStats();
  ASSERT_GT(after_first.windows_scored, 0u);
  EXPECT_EQ(after_first.windows_reused, 0u);
  const auto second = det.detect(frame_.bgr, frame_.depth, pdt::CameraIntrinsics{}, mount,
                                 2, 1.0 + 1 / 15.0);
  // The same windows again; those with a clear verdict (min_margin) are not scored again.
  const pdt::HogReuseStats after_second = det.hogReuseStats();
  EXPECT_EQ(after_second.windows_scored + after_second.windows_reused,
            2 * after_first.windows_scored);
  EXPECT_GT(after_second.windows_reused, 0u);
  ASSERT_EQ(second.persons.size(), first.persons.size());
  for (size_t i = 0; i < first.persons.size(); ++i) {
    EXPECT_EQ(second.persons[i].layer, first.persons[i].layer);
    EXPECT_EQ(second.persons[i].confidence, first.persons[i].confidence);
    EXPECT_EQ(second.persons[i].bbox, first.persons[i].bbox);
  }
}

}  // namespace
