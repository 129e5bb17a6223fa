// Full-frame baselines (hog_full, haar variants of the offline runner) and the shared
// box -> ground point projection, on a ray-cast depth image of known geometry and on a
// real Kinect frame (PCL's five_people.pcd).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pcd_frame.h"
#include "pdt/core/baseline_detectors.h"

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// A person-sized slab facing the camera: the plane x = gx in base_link, |y - gy| <= 0.25,
// 0 <= z <= 1.7, ray-cast into a 640x480 depth image; everything else invalid.
struct SlabScene {
  pdt::CameraIntrinsics k;
  Eigen::Isometry3f T = pdt::mountingTransform(1.1f, 10.0f * static_cast<float>(M_PI) / 180.0f);
  float gx = 3.0f, gy = 0.4f, half_width = 0.25f, height = 1.7f;
  cv::Mat depth;
  cv::Rect box;  // pixel box of the slab

  SlabScene() {
    T.translation().x() = 0.1f;
    depth = cv::Mat(480, 640, CV_32FC1, cv::Scalar(kNaN));
    int u0 = 640, u1 = -1, v0 = 480, v1 = -1;
    for (int v = 0; v < depth.rows; ++v) {
      for (int u = 0; u < depth.cols; ++u) {
        const Eigen::Vector3f d = T.linear() * Eigen::Vector3f((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0f);
        if (d.x() <= 0.0f) continue;
        const float s = (gx - T.translation().x()) / d.x();  // optical z of the hit (d.z = 1)
        const Eigen::Vector3f p = T.translation() + s * d;
        if (std::abs(p.y() - gy) > half_width || p.z() < 0.0f || p.z() > height) continue;
        depth.at<float>(v, u) = s;
        u0 = std::min(u0, u);
        u1 = std::max(u1, u);
        v0 = std::min(v0, v);
        v1 = std::max(v1, v);
      }
    }
    box = cv::Rect(u0, v0, u1 - u0 + 1, v1 - v0 + 1);
  }
};

TEST(BoxToPerson, FullBodyBoxGivesTheGroundPoint) {
  const SlabScene s;
  ASSERT_GT(s.box.area(), 1000);
  const auto d = pdt::boxToPerson(s.box, pdt::BoxCore::fullBody(), s.depth, s.k, s.T,
                                  pdt::DetectorLayer::kHog, 1.5);
  ASSERT_TRUE(d.has_value());
  EXPECT_NEAR(d->position_base.x(), s.gx, 0.05);
  EXPECT_NEAR(d->position_base.y(), s.gy, 0.05);
  EXPECT_FLOAT_EQ(d->position_base.z(), 0.0f);
  EXPECT_EQ(d->layer, pdt::DetectorLayer::kHog);
  EXPECT_DOUBLE_EQ(d->confidence, 1.5);
  EXPECT_EQ(d->bbox, s.box);
  // The body point lies on the slab: its optical z is the slab's depth along that ray.
  const Eigen::Vector3f p_base = s.T * d->position_camera;
  EXPECT_NEAR(p_base.x(), s.gx, 0.05);
  EXPECT_GT(p_base.z(), 0.8f);  // torso height, not the feet
  EXPECT_GT(d->covariance(0, 0), 0.0);
  EXPECT_GT(d->covariance(1, 1), 0.0);
  EXPECT_GT(d->covariance(2, 2), 9999.0);  // height unset
}

TEST(BoxToPerson, UpperBodyBoxGivesTheSameGroundPoint) {
  const SlabScene s;
  const cv::Rect head(s.box.x, s.box.y, s.box.width, s.box.height / 3);  // top third
  const auto d = pdt::boxToPerson(head, pdt::BoxCore::upperBody(), s.depth, s.k, s.T,
                                  pdt::DetectorLayer::kHaar, 4);
  ASSERT_TRUE(d.has_value());
  EXPECT_NEAR(d->position_base.x(), s.gx, 0.05);
  EXPECT_NEAR(d->position_base.y(), s.gy, 0.05);
}

TEST(BoxToPerson, NoDepthOrImplausibleWidthGivesNothing) {
  const SlabScene s;
  const cv::Rect empty_region(10, 10, 60, 120);  // no valid depth there
  EXPECT_FALSE(pdt::boxToPerson(empty_region, pdt::BoxCore::fullBody(), s.depth, s.k, s.T,
                                pdt::DetectorLayer::kHog, 0).has_value());
  pdt::BoxToPersonParams narrow;
  narrow.max_width_m = 0.2f;  // the slab box is ~0.5 m wide
  EXPECT_FALSE(pdt::boxToPerson(s.box, pdt::BoxCore::fullBody(), s.depth, s.k, s.T,
                                pdt::DetectorLayer::kHog, 0, narrow).has_value());
  const cv::Rect outside(700, 100, 50, 100);  // off the image
  EXPECT_FALSE(pdt::boxToPerson(outside, pdt::BoxCore::fullBody(), s.depth, s.k, s.T,
                                pdt::DetectorLayer::kHog, 0).has_value());
}

TEST(FullFrameBaselines, NothingOnABlankImage) {
  const cv::Mat blank(480, 640, CV_8UC3, cv::Scalar(128, 128, 128));
  EXPECT_TRUE(pdt::FullFrameHog().detect(blank).empty());
  pdt::HaarParams h;
  h.max_region_side = 640;
  EXPECT_TRUE(pdt::FullFrameHaar(h).detect(blank).empty());
}

TEST(FullFrameBaselines, MissingCascadeThrows) {
  pdt::HaarParams h;
  h.cascade_path = "/nonexistent/cascade.xml";
  EXPECT_THROW(pdt::FullFrameHaar{h}, std::runtime_error);
}

TEST(FullFrameBaselines, HogFindsPeopleInFivePeople) {
  pdt_test::PcdFrame f;
  const std::string path = pdt_test::sharedDataDir() + "/real/five_people.pcd";
  if (!pdt_test::loadPcdFrame(path, f)) PDT_REQUIRE_SHARED_DATA(std::string(path) + " not found");
  const std::vector<pdt::BaselineHit> hits = pdt::FullFrameHog().detect(f.bgr);
  // PCL's cloud frame: camera of unknown mounting; the floor comes from a level camera at
  // ~1 m, which is enough to check that the boxes hold depth and land in front of it.
  const Eigen::Isometry3f T = pdt::mountingTransform(1.0f, 0.0f);
  int projected = 0;
  for (const pdt::BaselineHit& h : hits) {
    std::printf("  hog box x=%d y=%d w=%d h=%d margin %.2f\n", h.rect.x, h.rect.y, h.rect.width,
                h.rect.height, h.confidence);
    const auto d = pdt::boxToPerson(h.rect, pdt::BoxCore::fullBody(), f.depth, {}, T,
                                    pdt::DetectorLayer::kHog, h.confidence);
    if (d && d->position_base.x() > 0.5f && d->position_base.x() < 8.0f) ++projected;
  }
  std::printf("full-frame HOG: %zu boxes on five_people.pcd, %d with a ground point\n",
              hits.size(), projected);
  // Measured (OpenCV 4.6): 3 boxes, on the three people in the middle; the two at the image
  // borders (cut at the knees and by the side) are not found. No box without a person.
  EXPECT_GE(static_cast<int>(hits.size()), 3);
  EXPECT_LE(static_cast<int>(hits.size()), 5);
  EXPECT_GE(projected, 3);
}

}  // namespace
