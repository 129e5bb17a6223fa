// The detector's unverified depth blobs (emit_depth_only, shipped on): a person half out of
// the image's side is sent as one, never as a person; a person whole in view who is not
// classified is one too, and the image's side is found with and without a registration band.
#include <gtest/gtest.h>

#include <cmath>

#include "pdt/core/blob.h"
#include "pdt/core/person_detector.h"
#include "shipped_config.h"
#include "synthetic_depth.h"

namespace {

const pdt::CameraIntrinsics kK;
const Eigen::Isometry3f kMount = pdt::mountingTransform(1.0f, 0.0f);

pdt::PersonDetectionResult detectScene(const pdt_test::Scene& scene) {
  pdt::PersonDetector det(pdt_test::shippedConfig().detector);
  const cv::Mat depth = pdt_test::renderDepth(scene, kK, kMount);
  const cv::Mat grey(depth.size(), CV_8UC3, cv::Scalar(128, 128, 128));  // nothing for HOG
  return det.detect(grey, depth, kK, kMount, 1, 0.0);
}

TEST(UnverifiedBlobs, AShippedConfigSendsThem) {
  EXPECT_TRUE(pdt_test::shippedConfig().detector.emit_depth_only);
}

// At 2 m the image's left edge is 1.22 m to the left: a body centred 1.32 m left shows a
// 0.13 m wide strip, narrower than blob_filter.yaml's min_width.
TEST(UnverifiedBlobs, APersonHalfOutOfTheImageIsAnUnverifiedBlob) {
  pdt_test::Scene scene;
  scene.addPerson(2.0f, 1.32f, 1.75f);
  const pdt::PersonDetectionResult res = detectScene(scene);
  bool narrow = false;
  for (const pdt::RejectedBlob& r : res.blobs.rejected) {
    narrow |= r.reason == pdt::BlobRejection::kTooNarrow && r.blob.bbox.x <= 2;
  }
  ASSERT_TRUE(narrow) << "the premise: the strip is rejected as too narrow";
  EXPECT_TRUE(res.persons.empty());
  ASSERT_EQ(res.unverified.size(), 1u);
  EXPECT_EQ(res.unverified[0].layer, pdt::DetectorLayer::kDepth);
  EXPECT_LE(res.unverified[0].bbox.x, 2);
  EXPECT_NEAR(res.unverified[0].position_base.x(), 2.0f + 0.1f, 0.25f);
}

// The same strip in the middle of the image is a thin object (a pole, a coat rack), no body.
TEST(UnverifiedBlobs, ANarrowObjectInViewIsNone) {
  pdt_test::Scene scene;
  scene.cylinders.push_back({2.0f, 0.3f, 0.06f, 0.06f, 0.0f, 1.75f});
  const pdt::PersonDetectionResult res = detectScene(scene);
  EXPECT_TRUE(res.persons.empty());
  EXPECT_TRUE(res.unverified.empty());
}

TEST(BorderContact, SidesWithAndWithoutARegistrationBand) {
  cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(3.0f));
  const cv::Rect strip(30, 100, 40, 300);
  EXPECT_FALSE(pdt::borderContact(depth, strip).left);  // the room shows beside it
  depth.colRange(0, 30).setTo(std::nanf(""));           // a 30 px band without depth
  EXPECT_TRUE(pdt::borderContact(depth, strip).left);
  EXPECT_FALSE(pdt::borderContact(depth, strip).right);
  EXPECT_TRUE(pdt::borderContact(depth, cv::Rect(600, 100, 40, 300)).right);
  EXPECT_FALSE(pdt::borderContact(depth, cv::Rect(300, 100, 40, 300)).left);
}

}  // namespace
