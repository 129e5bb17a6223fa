// Integrated detector on real Kinect frames (PCL's five_people.pcd and a desk scene,
// BSD-3-Clause; see /work/shared/data/README.md), and the Haar layer's gating.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <atomic>
#include <cstdio>
#include <future>
#include <limits>
#include <stdexcept>
#include <chrono>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "pcd_frame.h"
#include "shipped_config.h"
#include "pdt/core/person_detector.h"

namespace {

const std::vector<Eigen::Vector3f> kFivePeople = {
    {-0.92f, 0.20f, 2.17f}, {-0.60f, 0.22f, 2.42f}, {0.12f, 0.16f, 2.88f},
    {0.47f, 0.20f, 2.64f},  {0.76f, 0.23f, 1.93f}};

const char* layerName(pdt::DetectorLayer l) {
  return l == pdt::DetectorLayer::kHog ? "HOG" : l == pdt::DetectorLayer::kHaar ? "HAAR" : "DEPTH";
}

// The shipped detector (config/*.yaml, shipped_config.h).
pdt::PersonDetectorParams shippedParams() { return pdt_test::shippedConfig().detector; }

// The shipped detector with another HOG model: both models are held to the same bar.
pdt::PersonDetectorParams withModel(pdt::HogModel model) {
  pdt::PersonDetectorParams p = shippedParams();
  p.hog.model = model;
  return p;
}

// Detections within 0.3 m of one of the five people, across and along the optical axis
// (as pdt_eval/camera.py matches real frames); any other is a failure. Height is not
// compared: an upper-body detection (Haar, head-and-shoulders) sits at the chest, the truth
// at the whole body's centroid.
int peopleFound(const pdt::PersonDetectionResult& res) {
  int matched = 0;
  for (const auto& d : res.persons) {
    const bool near_truth = std::any_of(kFivePeople.begin(), kFivePeople.end(), [&](auto& t) {
      return std::hypot(d.position_camera.x() - t.x(), d.position_camera.z() - t.z()) <= 0.3f;
    });
    EXPECT_TRUE(near_truth) << "false positive at " << d.position_camera.transpose();
    matched += near_truth;
  }
  return matched;
}

class RealFrames : public ::testing::Test {
 protected:
  bool load(const std::string& name) {
    return pdt_test::loadPcdFrame(pdt_test::sharedDataDir() + "/real/" + name, frame_);
  }
  pdt::PersonDetectionResult run(pdt::PersonDetector& det, uint64_t frame = 1) {
    // The configured mounting is the prior, as for a bag without tf (the real camera's
    // differs: PCL's floor says 1.27 m, 4.4 deg; the floor tracker must overrule it).
    auto res = det.detect(frame_.bgr, frame_.depth, pdt::CameraIntrinsics{},
                          pdt_test::shippedConfig().camera.mounting(), frame, frame / 15.0);
    for (size_t i = 0; i < res.blobs.accepted.size(); ++i) {
      const auto& c = res.blobs.accepted[i].centroid;
      std::printf("blob %zu at (%.2f %.2f %.2f): HOG %.2f\n", i, c.x(), c.y(), c.z(),
                  res.hog[i].score);
    }
    for (const auto& d : res.persons) {
      std::printf("%s %.2f at (%.2f %.2f %.2f), base (%.2f %.2f)\n", layerName(d.layer),
                  d.confidence, d.position_camera.x(), d.position_camera.y(),
                  d.position_camera.z(), d.position_base.x(), d.position_base.y());
    }
    const auto& t = res.timings;
    std::printf("ms: seg %.2f filter %.2f hog %.2f haar %.2f total %.2f\n", t.segmentation,
                t.filter, t.hog, t.haar, t.total);
    return res;
  }
  pdt_test::PcdFrame frame_;
};

// The shipped HOG model (`both`: OpenCV's default or ours fires). OpenCV's default alone at
// the shipped threshold (0.6, chosen for `both` on the training split) finds 4 of the 5 and
// is not a shipped configuration.
class RealFramesModels : public RealFrames,
                         public ::testing::WithParamInterface<pdt::HogModel> {};

TEST_P(RealFramesModels, FivePeopleExactlyFiveDetections) {
  if (!load("five_people.pcd")) PDT_REQUIRE_SHARED_DATA("five_people.pcd not found");
  pdt::PersonDetector det(withModel(GetParam()));
  const auto res = run(det);
  EXPECT_EQ(res.persons.size(), 5u);
  std::vector<bool> taken(res.persons.size(), false);
  for (const auto& truth : kFivePeople) {
    int match = -1;
    for (size_t j = 0; j < res.persons.size(); ++j) {
      if (!taken[j] && (res.persons[j].position_camera - truth).norm() <= 0.3f) {
        match = static_cast<int>(j);
        break;
      }
    }
    EXPECT_GE(match, 0) << "no detection within 0.3 m of (" << truth.transpose() << ")";
    if (match >= 0) taken[match] = true;
  }
  for (size_t j = 0; j < res.persons.size(); ++j) {
    EXPECT_TRUE(taken[j]) << "false positive at " << res.persons[j].position_camera.transpose();
  }
}

TEST_P(RealFramesModels, DeskSceneNoDetection) {
  if (!load("no_people_desk.pcd")) PDT_REQUIRE_SHARED_DATA("no_people_desk.pcd not found");
  pdt::PersonDetector det(withModel(GetParam()));
  EXPECT_TRUE(run(det).persons.empty());
}

INSTANTIATE_TEST_SUITE_P(Shipped, RealFramesModels,
                         ::testing::Values(pdt::HogModel::kBoth),
                         [](const auto& info) {
                           return info.param == pdt::HogModel::kBoth ? "OursAndDefault"
                                                                     : "OpenCvDefault";
                         });

// A floor the depth never shows (floor fit off here; a shiny floor on a robot): the floor
// is the configured prior, which is wrong for this camera (1.10 m, 10 deg against PCL's
// 1.27 m, 4.4 deg). The floor-free second window must recover HOG hits the prior's windows
// miss, without a false one.
TEST_F(RealFrames, UnverifiedPriorFloorRetriedWithoutTheFloor) {
  if (!load("five_people.pcd")) PDT_REQUIRE_SHARED_DATA("five_people.pcd not found");
  const auto hogHits = [&](bool retry) {
    pdt::PersonDetectorParams p = shippedParams();
    p.segmentation.floor.estimate = false;
    p.use_haar = false;  // HOG alone: the retry is a HOG window
    p.unverified_floor_retry = retry;
    pdt::PersonDetector det(p);
    const auto res = run(det);
    EXPECT_EQ(res.floor.source, pdt::FloorSource::kMounting);
    return peopleFound(res);
  };
  const int without = hogHits(false), with = hogHits(true);
  std::printf("HOG people under the wrong, unverified prior: %d without the retry, %d with\n",
              without, with);
  EXPECT_GT(with, without);
}

// The same wrong, unverified prior with HOG's second window off: HOG margins fall short of
// the threshold. The depth head-and-shoulders profile, backed by a positive HOG margin
// (min_hog_margin_uncut, shipped 0.0), must recover people whose legs are in view, and
// nobody else.
TEST_F(RealFrames, ProfileBackedByHogMarginUnderAWrongPrior) {
  if (!load("five_people.pcd")) PDT_REQUIRE_SHARED_DATA("five_people.pcd not found");
  const auto people = [&](float min_margin) {
    pdt::PersonDetectorParams p = shippedParams();
    p.segmentation.floor.estimate = false;
    p.use_haar = false;
    p.unverified_floor_retry = false;
    p.head_shoulders.min_hog_margin_uncut = min_margin;
    // The contour-peak profile finds 3 of them with no HOG margin at all; this test is of
    // the HOG-backed rule alone.
    p.head_shoulders.peak_window = 0.0f;
    pdt::PersonDetector det(p);
    const auto res = run(det);
    return peopleFound(res);
  };
  ASSERT_FALSE(std::isnan(shippedParams().head_shoulders.min_hog_margin_uncut));
  const int hog_only = people(std::nanf(""));
  const int with_profile = people(shippedParams().head_shoulders.min_hog_margin_uncut);
  std::printf("people under the wrong prior: %d by HOG alone, %d with the profile\n", hog_only,
              with_profile);
  EXPECT_GT(with_profile, hog_only);
}

// min_head_top: on a floor the depth confirmed, a HOG hit is a person only if its blob's
// top (the head) is at least that high. With the limit between the five people's blob tops,
// exactly the hits on taller blobs stay HOG detections; the others stay accepted blobs.
// Under the mounting prior alone (floor fit off; this camera's prior is wrong) the tops are
// not trusted and every hit stays.
TEST_F(RealFrames, HogHitsBelowMinHeadTopAreNotPeople) {
  if (!load("five_people.pcd")) PDT_REQUIRE_SHARED_DATA("five_people.pcd not found");
  const auto hogTops = [&](float min_head_top, size_t* accepted, bool fit_floor = true) {
    pdt::PersonDetectorParams p = shippedParams();
    p.use_haar = false;
    p.min_head_top = min_head_top;
    p.segmentation.floor.estimate = fit_floor;
    pdt::PersonDetector det(p);
    const auto res = run(det);
    EXPECT_TRUE(res.floor.valid());
    EXPECT_EQ(res.floor.source == pdt::FloorSource::kMounting, !fit_floor);
    std::vector<float> tops;
    for (size_t i = 0; i < res.hog.size(); ++i) {
      if (res.hog[i].person) tops.push_back(res.blobs.accepted[i].top_height);
    }
    *accepted = res.blobs.accepted.size();
    std::sort(tops.begin(), tops.end());
    return tops;
  };
  size_t accepted_all = 0, accepted_limited = 0;
  const std::vector<float> all = hogTops(0.0f, &accepted_all);
  ASSERT_GE(all.size(), 2u);
  ASSERT_LT(all.front() + 0.02f, all.back());
  const float limit = 0.5f * (all.front() + all.back());
  const std::vector<float> kept = hogTops(limit, &accepted_limited);
  const auto expected = static_cast<size_t>(
      std::count_if(all.begin(), all.end(), [&](float t) { return t >= limit; }));
  std::printf("HOG hits: %zu with no limit, %zu with min_head_top %.2f m\n", all.size(),
              kept.size(), limit);
  EXPECT_EQ(kept.size(), expected);
  EXPECT_LT(kept.size(), all.size());
  for (float t : kept) EXPECT_GE(t, limit);
  EXPECT_EQ(accepted_limited, accepted_all);
  size_t accepted_prior = 0;
  const std::vector<float> prior_all = hogTops(0.0f, &accepted_prior, false);
  ASSERT_FALSE(prior_all.empty());
  ASSERT_LT(prior_all.front(), limit);  // else this half tests nothing
  EXPECT_EQ(hogTops(limit, &accepted_prior, false).size(), prior_all.size());
}

TEST_F(RealFrames, GroundPointsOnTheFloorAndCovariancesSet) {
  if (!load("five_people.pcd")) PDT_REQUIRE_SHARED_DATA("five_people.pcd not found");
  pdt::PersonDetector det(shippedParams());
  const auto res = run(det);
  ASSERT_TRUE(res.floor.valid());
  const Eigen::Isometry3f T = pdt::mountingOnFloor(std::nullopt, res.floor.plane);
  for (const auto& d : res.persons) {
    // base_link x is forward: about the optical depth for people seen nearly head-on.
    EXPECT_NEAR(d.position_base.x(), d.position_camera.z(), 0.3f);
    EXPECT_NEAR(d.position_base.y(), -d.position_camera.x(), 0.1f);
    EXPECT_GT(d.covariance(0, 0), 0.0);
    EXPECT_GT(d.covariance(1, 1), 0.0);
    EXPECT_GT(d.covariance(2, 2), 9999.0);
  }
  // mountingOnFloor inverts floorFromMounting.
  const pdt::FloorPlane back = pdt::floorFromMounting(T);
  EXPECT_GT(back.normal.dot(res.floor.plane.normal), 0.999f);
  EXPECT_NEAR(back.offset, res.floor.plane.offset, 1e-4f);
}

TEST(PersonDetector, RejectsUnregisteredImages) {
  pdt::PersonDetector det(shippedParams());
  const cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(2.0f));
  EXPECT_THROW(det.detect(cv::Mat(240, 320, CV_8UC3), depth, {}, std::nullopt, 1, 0.0),
               std::invalid_argument);
  EXPECT_THROW(det.detect(cv::Mat(480, 640, CV_8UC1), depth, {}, std::nullopt, 1, 0.0),
               std::invalid_argument);
}

TEST(PersonWindow, StandingBlobFromTheFloor) {
  // Camera 1.1 m above a level floor; a 1.8 m person whose head top is at the bbox top.
  pdt::FloorEstimate floor;
  floor.source = pdt::FloorSource::kMounting;
  floor.plane.offset = 1.1f;
  pdt::Blob b;
  b.centroid = {0.0f, 0.2f, 3.0f};
  b.bbox = cv::Rect(290, 60, 60, 315);
  b.top_height = 1.8f;
  const pdt::CameraIntrinsics k;
  const pdt::PersonWindow w = pdt::personWindow(b, floor, k, pdt::PersonDetectorParams{});
  EXPECT_NEAR(w.u, k.cx, 1e-3f);
  EXPECT_NEAR(w.v_top, 60.0f, 1e-3f);
  EXPECT_NEAR(w.v_bottom, k.cy + k.fy * 1.1f / 3.0f, 0.5f);  // feet on the floor
  b.bbox.y = 0;  // head cut by the image top: the head comes from the assumed height
  const pdt::PersonWindow cut = pdt::personWindow(b, floor, k, pdt::PersonDetectorParams{});
  EXPECT_NEAR(cut.v_top, k.cy + k.fy * (1.1f - 1.8f) / 3.0f, 0.5f);
}

TEST_F(RealFrames, HaarOnlyWhenHogFindsNobody) {
  if (!load("five_people.pcd")) PDT_REQUIRE_SHARED_DATA("five_people.pcd not found");
  std::atomic<int> calls{0};
  std::atomic<size_t> regions{0};
  const pdt::HaarDetectFn counting = [&](const pdt::HaarRequest& r) {
    ++calls;
    regions = r.regions.size();
    return std::vector<pdt::HaarDetection>{};
  };
  {
    pdt::PersonDetector det(shippedParams(), counting);
    const auto res = run(det);
    ASSERT_FALSE(res.persons.empty());
    EXPECT_FALSE(res.haar_requested);
    EXPECT_EQ(calls, 0);
  }
  {
    pdt::PersonDetectorParams p = shippedParams();
    p.hog.hit_threshold = 1e9;  // HOG can never fire: the fallback must be asked
    pdt::PersonDetector det(p, counting);
    const auto res = run(det, 2);
    EXPECT_TRUE(res.haar_requested);
    EXPECT_EQ(calls, 1);
    EXPECT_GT(regions, 0u);
    EXPECT_EQ(res.haar_frame, std::optional<uint64_t>(2));
  }
}

// haar_gate blob: the cascade is asked in a frame where HOG found people, on the blobs HOG
// turned down only; a Haar hit on a person HOG found is the same person, not a second one.
TEST_F(RealFrames, HaarGateBlobLooksAtTheBlobsHogTurnedDown) {
  if (!load("five_people.pcd")) PDT_REQUIRE_SHARED_DATA("five_people.pcd not found");
  std::vector<cv::Rect> asked;
  std::vector<cv::Rect> answer;  // what the fake cascade reports
  const pdt::HaarDetectFn fake = [&](const pdt::HaarRequest& r) {
    for (const pdt::HaarRegion& g : r.regions) asked.push_back(g.rect);
    std::vector<pdt::HaarDetection> out;
    for (const cv::Rect& a : answer) out.push_back({a, 5});
    return out;
  };
  pdt::PersonDetectorParams p = shippedParams();
  ASSERT_EQ(p.haar_gate, pdt::HaarGate::kFrame) << "the shipped gate is the paper's";
  p.haar.asynchronous = false;
  p.haar_gate = pdt::HaarGate::kBlob;
  p.haar_max_depth = 7.0f;  // the two blobs HOG turns down here are 4.7 and 6.3 m away
  pdt::PersonDetector det(p, fake);
  const auto first = run(det, 1);
  std::vector<cv::Rect> hog_boxes;
  for (const auto& d : first.persons) {
    if (d.layer == pdt::DetectorLayer::kHog) hog_boxes.push_back(d.bbox);
  }
  ASSERT_EQ(hog_boxes.size(), 5u);
  EXPECT_TRUE(first.haar_requested);
  ASSERT_FALSE(asked.empty());
  for (const cv::Rect& region : asked) {
    for (const cv::Rect& person : hog_boxes) {
      // A region is a padded blob box: none is centred on a person HOG found.
      const cv::Point2f rc(region.x + 0.5f * region.width, region.y + 0.5f * region.height);
      const cv::Point2f pc(person.x + 0.5f * person.width, person.y + 0.5f * person.height);
      EXPECT_GT(cv::norm(rc - pc), 5.0) << "region " << region << " is person " << person;
    }
  }
  // The upper body of the first HOG person, reported by the cascade: still five persons.
  const cv::Rect& b = hog_boxes.front();
  answer = {cv::Rect(b.x, b.y, b.width, b.height / 2)};
  const auto second = run(det, 2);
  EXPECT_TRUE(second.haar_requested);
  EXPECT_EQ(second.persons.size(), first.persons.size());
  int hog = 0;
  for (const auto& d : second.persons) hog += d.layer == pdt::DetectorLayer::kHog;
  EXPECT_EQ(hog, 5);
}

TEST_F(RealFrames, AsyncHaarResultUsedOnTheNextFrame) {
  if (!load("five_people.pcd")) PDT_REQUIRE_SHARED_DATA("five_people.pcd not found");
  std::atomic<int> calls{0};
  std::promise<void> gate, gate1;
  std::shared_future<void> open = gate.get_future().share(), open1 = gate1.get_future().share();
  // An upper body over the leftmost person. Frame 1's answer is held back until frame 1 is
  // done, later requests until the end: frame 2 can only see frame 1's answer.
  const pdt::HaarDetectFn fake = [&](const pdt::HaarRequest& r) {
    (r.frame_id > 1 ? open : open1).wait();
    ++calls;
    pdt::HaarDetection d;
    d.rect = cv::Rect(40, 80, 120, 150);
    d.neighbours = 5;
    return std::vector<pdt::HaarDetection>{d};
  };
  pdt::PersonDetectorParams p;  // asynchronous (the default), latency 1 frame
  p.hog.hit_threshold = 1e9;
  pdt::PersonDetector det(p, fake);
  struct Opener {  // destroyed before `det`, so the worker is never left waiting
    std::promise<void>& g;
    ~Opener() { g.set_value(); }
  } opener{gate};
  const auto first = run(det, 1);
  EXPECT_TRUE(first.haar_requested);
  EXPECT_FALSE(first.haar_frame.has_value());
  gate1.set_value();
  for (int i = 0; i < 500 && calls < 1; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // let the worker store it
  const auto second = run(det, 2);
  ASSERT_EQ(second.haar_frame, std::optional<uint64_t>(1));
  ASSERT_EQ(second.persons.size(), 1u);
  EXPECT_EQ(second.persons[0].layer, pdt::DetectorLayer::kHaar);
  EXPECT_NEAR(second.persons[0].position_camera.x(), kFivePeople[0].x(), 0.3f);
  EXPECT_NEAR(second.persons[0].position_camera.z(), kFivePeople[0].z(), 0.3f);
}

}  // namespace

namespace {

// Depth of a Haar box's scene: a 100x80 box at (200, 100), body at 2.5 m, room at 5 m.
cv::Mat haarScene(bool solid, bool hair_dropout) {
  cv::Mat d(480, 640, CV_32F, cv::Scalar(5.0f));
  const cv::Rect box(200, 100, 100, 80);
  if (solid) {
    d(box) = 2.5f;  // a cabinet front filling the whole box
    return d;
  }
  d(cv::Rect(235, 100, 30, 30)) = 2.5f;  // head, narrower than the shoulders
  d(cv::Rect(200, 130, 100, 50)) = 2.5f;  // shoulders and chest
  if (hair_dropout) d(cv::Rect(235, 100, 30, 12)) = std::numeric_limits<float>::quiet_NaN();
  return d;
}

}  // namespace

TEST(UpperBodySilhouette, HeadAndShouldersPassASolidBoxDoesNot) {
  const pdt::PersonDetectorParams p = shippedParams();
  const cv::Rect box(200, 100, 100, 80);
  EXPECT_TRUE(pdt::upperBodySilhouette(haarScene(false, false), box, 2.5f, p));
  EXPECT_TRUE(pdt::upperBodySilhouette(haarScene(false, true), box, 2.5f, p));
  EXPECT_FALSE(pdt::upperBodySilhouette(haarScene(true, false), box, 2.5f, p));
  // Nothing at the box's depth at all (a picture on a far wall): no head.
  EXPECT_FALSE(pdt::upperBodySilhouette(cv::Mat(480, 640, CV_32F, cv::Scalar(5.0f)), box, 2.5f,
                                        p));
}

namespace {

// An upper body at 2.3 m seen by a 525 px camera: a head of `head_m` breadth, 0.22 m tall,
// on 0.45 m shoulders, the room at 6 m. Returns the depth and the cascade's box around it.
std::pair<cv::Mat, cv::Rect> upperBodyScene(float head_m) {
  const float z = 2.3f, f = 525.0f;
  const auto px = [&](float m) { return static_cast<int>(std::lround(m * f / z)); };
  cv::Mat d(480, 640, CV_32F, cv::Scalar(6.0f));
  const int cx = 320, top = 150;
  d(cv::Rect(cx - px(head_m) / 2, top, px(head_m), px(0.22f))) = z;
  d(cv::Rect(cx - px(0.45f) / 2, top + px(0.25f), px(0.45f), px(0.40f))) = z;
  const int w = px(0.80f);
  return {d, cv::Rect(cx - w / 2, top - px(0.08f), w, px(0.70f))};
}

}  // namespace

TEST(HeadBreadth, AHeadIsMeasuredAtItsWidestARobotsHeadIsTooWide) {
  const pdt::PersonDetectorParams p = shippedParams();
  pdt::CameraIntrinsics k;
  k.fx = k.fy = 525.0f;
  k.cx = 319.5f;
  k.cy = 239.5f;
  const float band = p.haar_silhouette_band, head_band = p.head_shoulders.head_band;
  // Adult head breadth 0.14-0.17 m, 0.2 m with hair; a humanoid robot's head 0.35 m.
  for (const float head : {0.16f, 0.20f, 0.35f}) {
    const auto [depth, box] = upperBodyScene(head);
    EXPECT_NEAR(pdt::headBreadth(depth, k, box, 2.3f, band, head_band), head, 0.01f) << head;
  }
  // A dome: the head's top rows are narrow, its widest row is what counts.
  auto [dome, box] = upperBodyScene(0.35f);
  dome(cv::Rect(box.x, box.y, box.width, 8 + static_cast<int>(0.08f * 525.0f / 2.3f))) = 6.0f;
  dome(cv::Rect(320 - 10, 150, 20, 8)) = 2.3f;
  EXPECT_NEAR(pdt::headBreadth(dome, k, box, 2.3f, band, head_band), 0.35f, 0.01f);
  // Nothing at the box's depth in the head's columns.
  EXPECT_EQ(pdt::headBreadth(cv::Mat(480, 640, CV_32F, cv::Scalar(6.0f)), k, box, 2.3f, band,
                             head_band),
            0.0f);
  // A wall 0.2 m behind the head is within `band`: measured as one run with it, unless the
  // run ends at the depth step (max_step, as own_model_head_breadth passes it). The box
  // starts at the head's top, as a HOG window on a blob does.
  auto [walled, wall_box] = upperBodyScene(0.16f);
  cv::Mat wall = walled(wall_box);
  wall.setTo(2.5f, wall == 6.0f);
  wall_box.y = 150;
  EXPECT_GT(pdt::headBreadth(walled, k, wall_box, 2.3f, band, head_band), 0.5f);
  EXPECT_NEAR(pdt::headBreadth(walled, k, wall_box, 2.3f, band, head_band, 0.05f), 0.16f, 0.01f);
  // The shipped configuration applies it with head_shoulders' anthropometric limit.
  EXPECT_TRUE(p.upper_body_head_breadth);
  // ... and to what our SVM alone calls a standing person (test_own_model_head.py).
  EXPECT_TRUE(p.own_model_head_breadth);
  EXPECT_LT(0.20f, p.head_shoulders.max_head_width);
  EXPECT_GT(0.35f, p.head_shoulders.max_head_width);
}
