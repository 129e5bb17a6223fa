// Haar fallback wiring: cascade loading, the asynchronous single-slot worker, frame tags
// and the latency window. The detector is injected so the tests control its timing.
#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <chrono>
#include <future>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "image_noise.h"
#include "pcd_frame.h"
#include "pdt/core/haar_fallback.h"
#include "shipped_config.h"

namespace {

using namespace std::chrono_literals;

// One detection whose x encodes the frame it was computed for.
std::vector<pdt::HaarDetection> tagFrame(const pdt::HaarRequest& r) {
  pdt::HaarDetection d;
  d.rect = cv::Rect(static_cast<int>(r.frame_id), 0, 10, 10);
  return {d};
}

pdt::HaarRequest request(uint64_t frame) {
  const cv::Mat img(48, 64, CV_8UC3, cv::Scalar(90, 90, 90));
  return pdt::makeHaarRequest(frame, img, {cv::Rect(0, 0, 64, 48)});
}

std::optional<pdt::HaarResult> waitForResult(pdt::HaarFallback& f) {
  for (int i = 0; i < 500; ++i) {  // up to 5 s: a stuck worker fails instead of hanging
    if (auto r = f.poll()) return r;
    std::this_thread::sleep_for(10ms);
  }
  return std::nullopt;
}

TEST(HaarCascade, MissingFileThrowsNamingIt) {
  pdt::HaarParams p;
  p.cascade_path = "/nonexistent/upperbody.xml";
  try {
    pdt::HaarCascadeDetector d(p);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/upperbody.xml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("opencv-data"), std::string::npos);
  }
}

TEST(HaarCascade, UpperBodyCascadeRunsOnRegions) {
  pdt::HaarParams p;
  if (!pdt_test::fileExists(p.cascade_path)) GTEST_SKIP() << p.cascade_path << " missing";
  pdt::HaarCascadeDetector d(p);
  const cv::Mat img(480, 640, CV_8UC3, cv::Scalar(128, 128, 128));
  // A region sticking out of the image is clipped, an empty one dropped.
  const auto req = pdt::makeHaarRequest(3, img, {cv::Rect(500, 300, 400, 400), cv::Rect()});
  ASSERT_EQ(req.regions.size(), 1u);
  EXPECT_EQ(req.regions[0].rect, cv::Rect(500, 300, 140, 180));
  EXPECT_TRUE(d.detect(req).empty());  // nothing on a uniform image
}

TEST(HaarFallback, ResultCarriesItsFrameId) {
  pdt::HaarFallback f(pdt::HaarParams{}, tagFrame);
  ASSERT_TRUE(f.asynchronous());
  f.submit(request(7));
  const auto r = waitForResult(f);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->frame_id, 7u);
  ASSERT_EQ(r->detections.size(), 1u);
  EXPECT_EQ(r->detections[0].rect.x, 7);
  EXPECT_FALSE(f.poll().has_value());  // taken once
}

TEST(HaarFallback, SlowRequestNeitherBlocksSubmitNorQueuesStaleFrames) {
  std::promise<void> gate;
  std::shared_future<void> open = gate.get_future().share();
  std::atomic<bool> started{false};
  std::mutex m;
  std::vector<uint64_t> processed;
  pdt::HaarFallback f(pdt::HaarParams{}, [&](const pdt::HaarRequest& r) {
    {
      std::lock_guard<std::mutex> lock(m);
      processed.push_back(r.frame_id);
    }
    started = true;
    open.wait();  // the first request stalls until the test opens the gate
    return tagFrame(r);
  });
  f.submit(request(1));
  for (int i = 0; i < 500 && !started; ++i) std::this_thread::sleep_for(10ms);
  ASSERT_TRUE(started);
  // The worker is stuck on frame 1: submits must still return (5 s guard against a hang).
  for (uint64_t frame : {2u, 3u, 4u}) {
    auto done = std::async(std::launch::async, [&f, frame] { f.submit(request(frame)); });
    ASSERT_EQ(done.wait_for(5s), std::future_status::ready) << "submit blocked";
  }
  EXPECT_EQ(f.droppedRequests(), 2u);  // 2 and 3 replaced before they started
  EXPECT_EQ(f.stats().replaced, 2u);
  gate.set_value();
  std::vector<uint64_t> results;
  for (int i = 0; i < 5000 && (results.empty() || results.back() != 4u); ++i) {
    if (auto r = f.poll()) results.push_back(r->frame_id);
    std::this_thread::sleep_for(1ms);
  }
  // Frame 1's result may be overwritten by frame 4's before it is polled; frame 4 arrives.
  ASSERT_FALSE(results.empty());
  EXPECT_EQ(results.back(), 4u);
  std::lock_guard<std::mutex> lock(m);
  EXPECT_EQ(processed, (std::vector<uint64_t>{1u, 4u}));
}

// The policy the cascade runs under, seen from inside the worker.
int workerPolicy(bool idle_priority, std::string* error) {
  pdt::HaarParams p;
  p.idle_priority = idle_priority;
  std::atomic<int> policy{-1};
  pdt::HaarFallback f(p, [&](const pdt::HaarRequest& r) {
    sched_param sp{};
    int pol = -1;
    if (pthread_getschedparam(pthread_self(), &pol, &sp) == 0) policy = pol;
    return tagFrame(r);
  });
  *error = f.workerPriorityError();
  f.submit(request(1));
  EXPECT_TRUE(waitForResult(f).has_value());
  return policy;
}

// On a core shared with the frame's stages, a 20-30 ms cascade at equal priority would
// take half the core from the next frame; at SCHED_IDLE it only gets what they leave.
TEST(HaarFallback, WorkerRunsAtIdlePriorityUnlessAskedNotTo) {
  std::string error = "unset";
  EXPECT_EQ(workerPolicy(true, &error), SCHED_IDLE);
  EXPECT_EQ(error, "");
  EXPECT_EQ(workerPolicy(false, &error), SCHED_OTHER);
  EXPECT_EQ(error, "");
}

// Freshness is stamp time: at 15 Hz a result one frame old is used, two frames old is not;
// at 30 Hz (frames 33 ms apart) a result two frames old is still within 0.1 s.
TEST(HaarFallback, SynchronousModeAndLatencyWindowInTime) {
  pdt::HaarParams p;
  p.asynchronous = false;
  p.max_latency = 0.1;
  pdt::HaarFallback f(p, tagFrame);
  const auto at = [](uint64_t frame, double stamp) {
    auto r = request(frame);
    r.stamp = stamp;
    return r;
  };
  f.submit(at(3, 3 / 15.0));
  EXPECT_FALSE(f.pollFresh(5, 5 / 15.0).has_value());  // 133 ms old: dropped
  EXPECT_FALSE(f.poll().has_value());                  // and gone
  f.submit(at(4, 4 / 15.0));
  const auto r = f.pollFresh(5, 5 / 15.0);  // 67 ms old: used
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->frame_id, 4u);
  f.submit(at(5, 5 / 15.0));
  ASSERT_TRUE(f.pollFresh(5, 5 / 15.0).has_value());  // same frame (synchronous use)
  f.submit(at(10, 10 / 30.0));
  EXPECT_TRUE(f.pollFresh(12, 12 / 30.0).has_value());  // 2 frames at 30 Hz = 67 ms: used
  f.submit(at(20, 2.0));
  EXPECT_FALSE(f.pollFresh(21, 1.0).has_value());  // stamps went back (a reset stream)
  // Five cascade runs; only the first result was too old (a reset stream is not "old").
  const pdt::HaarStats st = f.stats();
  EXPECT_EQ(st.completed, 5u);
  EXPECT_EQ(st.stale, 1u);
  EXPECT_EQ(st.replaced, 0u);
  EXPECT_GE(st.last_cascade_ms, 0.0);
}

// The real five_people frame with camera noise of `sigma` grey levels (fixed seed).
using pdt_test::noisy;

pdt::HaarRequest at(uint64_t frame, const cv::Mat& bgr, const cv::Rect& box, double stamp) {
  return pdt::makeHaarRequest(frame, bgr, {box}, stamp);
}

// A robot standing in a room: the same region, the same picture up to camera noise and a
// box that moved by two pixels. The shipped config scans it once and then gives that
// scan's detections again; the whole frame at 640 px (as the Haar-only baseline scans it)
// so that there are detections to give.
TEST(HaarReuse, AnUnchangedRegionGetsItsLastScansDetectionsWithoutAScan) {
  pdt_test::PcdFrame f;
  const std::string path = pdt_test::sharedDataDir() + "/real/five_people.pcd";
  if (!pdt_test::loadPcdFrame(path, f)) PDT_REQUIRE_SHARED_DATA(path + " not found");
  pdt::HaarParams p = pdt_test::shippedConfig().detector.haar;
  ASSERT_GT(p.reuse_max_grey_step, 0.0) << "the shipped config reuses unchanged regions";
  p.max_region_side = 640;
  pdt::HaarFallback fallback(p);
  const cv::Rect box(0, 0, 640, 480), moved(2, 2, 636, 476);
  fallback.submit(at(1, noisy(f.bgr, 2.0, 1), box, 10.0));
  const auto first = fallback.poll();
  ASSERT_TRUE(first.has_value());
  ASSERT_FALSE(first->detections.empty()) << "the frame should give the cascade hits";
  fallback.submit(at(2, noisy(f.bgr, 2.0, 2), moved, 10.0 + 1 / 30.0));
  const auto second = fallback.poll();
  ASSERT_TRUE(second.has_value());
  ASSERT_EQ(second->detections.size(), first->detections.size());
  for (size_t i = 0; i < first->detections.size(); ++i) {
    EXPECT_EQ(second->detections[i].rect, first->detections[i].rect);
    EXPECT_EQ(second->detections[i].neighbours, first->detections[i].neighbours);
  }
  const pdt::HaarStats st = fallback.stats();
  EXPECT_EQ(st.regions_run, 1u);
  EXPECT_EQ(st.regions_reused, 1u);
  EXPECT_EQ(st.completed, 2u);
}

// Anything that could change the cascade's answer scans the region again: something new in
// the picture, a box that moved, a result older than reuse_max_age, a stream that went back.
TEST(HaarReuse, AChangedPictureBoxOrAnOldScanIsScannedAgain) {
  pdt_test::PcdFrame f;
  const std::string path = pdt_test::sharedDataDir() + "/real/five_people.pcd";
  if (!pdt_test::loadPcdFrame(path, f)) PDT_REQUIRE_SHARED_DATA(path + " not found");
  const pdt::HaarParams p = pdt_test::shippedConfig().detector.haar;
  pdt::HaarCascadeDetector d(p);
  const cv::Rect box(100, 60, 300, 400);
  const double t0 = 5.0;
  d.detect(at(1, f.bgr, box, t0));
  ASSERT_EQ(d.regionsRun(), 1u);
  // An arm raised: a 24x24 px patch 30 grey levels brighter.
  cv::Mat arm = f.bgr.clone();
  arm(cv::Rect(200, 150, 24, 24)) += cv::Scalar::all(30);
  d.detect(at(2, arm, box, t0 + 0.1));
  EXPECT_EQ(d.regionsRun(), 2u);
  d.detect(at(3, arm, box + cv::Point(40, 0), t0 + 0.2));  // the blob moved by 13 %
  EXPECT_EQ(d.regionsRun(), 3u);
  d.detect(at(4, arm, box + cv::Point(40, 0), t0 + 0.3));  // unchanged: reused
  EXPECT_EQ(d.regionsRun(), 3u);
  EXPECT_EQ(d.regionsReused(), 1u);
  d.detect(at(5, arm, box + cv::Point(40, 0), t0 + 0.2 + p.reuse_max_age + 0.01));  // too old
  EXPECT_EQ(d.regionsRun(), 4u);
  d.detect(at(6, arm, box + cv::Point(40, 0), t0));  // stamps went back: a looped bag
  EXPECT_EQ(d.regionsRun(), 5u);
  EXPECT_EQ(d.regionsReused(), 1u);
}

TEST(HaarReuse, CameraNoiseIsTheSamePictureASmallBrightPatchIsNot) {
  pdt_test::PcdFrame f;
  const std::string path = pdt_test::sharedDataDir() + "/real/five_people.pcd";
  if (!pdt_test::loadPcdFrame(path, f)) PDT_REQUIRE_SHARED_DATA(path + " not found");
  const double step = pdt_test::shippedConfig().detector.haar.reuse_max_grey_step;
  const cv::Rect box(100, 60, 300, 400);
  const auto region = [&](const cv::Mat& bgr) { return at(0, bgr, box, 0.0).regions[0]; };
  const pdt::HaarRegion before = region(noisy(f.bgr, 3.0, 7));
  EXPECT_TRUE(pdt::sameRegionPicture(before, region(noisy(f.bgr, 3.0, 8)), step));
  cv::Mat patch = f.bgr.clone();
  patch(cv::Rect(250, 250, 16, 16)) += cv::Scalar::all(20);  // a hand, 16 px
  EXPECT_FALSE(pdt::sameRegionPicture(before, region(patch), step));
}

}  // namespace
