// HOG layer: window geometry, model loading, and the default people detector on a real
// Kinect frame (PCL's five_people.pcd, BSD-3-Clause; see /work/shared/data/README.md).
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "pcd_frame.h"
#include "pdt/core/camera.h"
#include "pdt/core/hog_classifier.h"
#include "shipped_config.h"

namespace {

// Repository root from this file's path (CMake compiles tests with absolute paths).
std::string repoFile(const std::string& rel) {
  const std::string here = __FILE__;
  return here.substr(0, here.rfind("/test/gtest/")) + "/" + rel;
}

// Window of a person with ground point below the optical-frame centroid `c` on PCL's test
// floor plane (normal pointing down, camera 1.266 m above), head `height` above the floor.
pdt::PersonWindow windowOnPclFloor(const Eigen::Vector3f& c, float height) {
  const Eigen::Vector3f n_down = Eigen::Vector3f(-0.0103586f, 0.997011f, 0.0765573f).normalized();
  const float d = 1.26614f - n_down.dot(c);  // centroid height above the floor
  const Eigen::Vector3f ground = c + d * n_down;
  const Eigen::Vector3f head = ground - height * n_down;
  const pdt::CameraIntrinsics k;
  const auto v = [&](const Eigen::Vector3f& p) { return k.fy * p.y() / p.z() + k.cy; };
  return {k.fx * c.x() / c.z() + k.cx, v(head), v(ground)};
}

// Our model and OpenCV's default, each as its own cv::HOGDescriptor.
struct TwoModels {
  cv::HOGDescriptor ours, inria;
  explicit TwoModels(const std::string& model_path) {
    pdt::loadHogModel(model_path, ours);
    inria.setSVMDetector(cv::HOGDescriptor::getDefaultPeopleDetector());
  }
};

// A model's margin on a crop of exactly one window, as cv::HOGDescriptor::detect scores it.
double detectMargin(const cv::HOGDescriptor& hog, const cv::Mat& crop) {
  std::vector<cv::Point> loc;
  std::vector<double> weights;
  hog.detect(crop, loc, weights, -1e9, cv::Size(8, 8), cv::Size(0, 0));
  EXPECT_EQ(weights.size(), 1u);
  return weights.empty() ? -1e9 : weights[0];
}

TEST(HogWindow, BodySpansTheWindowsBodyRows) {
  // A white "body" from row 100 to 340 (240 px) centred on column 320.
  cv::Mat img(480, 640, CV_8UC3, cv::Scalar(0, 0, 0));
  cv::rectangle(img, cv::Rect(300, 100, 40, 240), cv::Scalar(255, 255, 255), cv::FILLED);
  const pdt::PersonWindow w{320.0f, 100.0f, 340.0f};
  const cv::Mat win = pdt::extractWindowRegion(img, w, 1.0f, {64, 128}, 16.0f, 96.0f, 0);
  ASSERT_EQ(win.size(), cv::Size(64, 128));
  cv::Mat gray;
  cv::cvtColor(win, gray, cv::COLOR_BGR2GRAY);
  EXPECT_LT(gray.at<uchar>(12, 32), 30);   // above the head: background
  EXPECT_GT(gray.at<uchar>(20, 32), 220);  // just below the head top
  EXPECT_GT(gray.at<uchar>(108, 32), 220); // just above the feet
  EXPECT_LT(gray.at<uchar>(116, 32), 30);  // below the feet
  EXPECT_LT(gray.at<uchar>(64, 20), 30);   // beside the body (16 px wide in the window)
}

TEST(HogWindow, CutBodyIsBorderReplicated) {
  cv::Mat img(480, 640, CV_8UC3, cv::Scalar(0, 0, 0));
  img.rowRange(400, 480).setTo(cv::Scalar(200, 200, 200));
  // Feet 200 px below the image: the lower window rows repeat the last image row.
  const pdt::PersonWindow w{320.0f, 200.0f, 680.0f};
  const cv::Mat win = pdt::extractWindowRegion(img, w, 1.0f, {64, 128}, 16.0f, 96.0f, 8);
  ASSERT_EQ(win.size(), cv::Size(80, 144));
  EXPECT_EQ(win.at<cv::Vec3b>(143, 40)[0], 200);
}

TEST(HogModelFile, MissingFileThrowsNamingIt) {
  pdt::HogParams p;
  p.model = pdt::HogModel::kFile;
  p.model_path = "/nonexistent/hog.yml";
  try {
    pdt::HogClassifier c(p);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/hog.yml"), std::string::npos);
  }
}

TEST(HogModelFile, ShippedModelLoads) {
  pdt::HogParams p;
  p.model = pdt::HogModel::kFile;
  p.model_path = repoFile("models/hog_svm_pdt.yml");
  if (!pdt_test::fileExists(p.model_path)) GTEST_SKIP() << p.model_path << " not trained yet";
  const pdt::HogClassifier c(p);
  EXPECT_EQ(c.descriptor().winSize, cv::Size(64, 128));
  EXPECT_TRUE(c.descriptor().gammaCorrection);
}

class RealFrame : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!pdt_test::loadPcdFrame(pdt_test::sharedDataDir() + "/real/five_people.pcd", frame_)) {
      PDT_REQUIRE_SHARED_DATA("five_people.pcd not found");
    }
  }
  pdt_test::PcdFrame frame_;
};

TEST_F(RealFrame, DefaultModelFiresOnRealPeople) {
  const pdt::HogClassifier hog(pdt::HogParams{});
  // Three of the five people (back views, legs cut by the image bottom); the other two
  // (half hidden and the nearest, cut at the hips) are below the default model's threshold.
  const Eigen::Vector3f people[] = {{-0.92f, 0.20f, 2.17f}, {-0.60f, 0.22f, 2.42f},
                                    {0.47f, 0.20f, 2.64f}};
  for (const auto& c : people) {
    const auto hit = hog.classify(frame_.bgr, windowOnPclFloor(c, 1.75f));
    ASSERT_TRUE(hit.has_value());
    std::printf("person at x=%.2f: score %.2f\n", c.x(), hit->score);
    EXPECT_TRUE(hit->person) << "person at x=" << c.x() << " score " << hit->score;
    // The hit lies on the person: its centre within 40 px of the body axis.
    const float u = 525.0f * c.x() / c.z() + 319.5f;
    EXPECT_NEAR(hit->rect.x + 0.5f * hit->rect.width, u, 40.0f);
  }
}

TEST_F(RealFrame, DefaultModelSilentOnUniformAndNoise) {
  const pdt::HogClassifier hog(pdt::HogParams{});
  cv::Mat uniform(480, 640, CV_8UC3, cv::Scalar(128, 128, 128));
  cv::Mat noise(480, 640, CV_8UC3);
  cv::RNG rng(7);
  rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(128), cv::Scalar::all(40));
  const pdt::PersonWindow w = windowOnPclFloor({-0.92f, 0.20f, 2.17f}, 1.75f);
  for (const cv::Mat* img : {&uniform, &noise}) {
    const auto hit = hog.classify(*img, w);
    ASSERT_TRUE(hit.has_value());
    EXPECT_FALSE(hit->person) << "score " << hit->score;
  }
}

// The one-window path (one descriptor, each model's SVM applied to it) scores what
// cv::HOGDescriptor::detect scores, model by model, on the real frame's people and on
// noise, for the shipped kBoth pairing.
TEST_F(RealFrame, OneWindowScoreEqualsOpenCvDetect) {
  pdt::HogParams p;
  p.model = pdt::HogModel::kBoth;
  p.model_path = repoFile("models/hog_svm_pdt.yml");
  p.scales = {1.0f};
  p.stop_at_first_hit = false;
  const pdt::HogClassifier both(p);
  const TwoModels models(p.model_path);
  cv::Mat noise(480, 640, CV_8UC3);
  cv::RNG rng(3);
  rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(128), cv::Scalar::all(40));
  const Eigen::Vector3f spots[] = {{-0.92f, 0.20f, 2.17f}, {0.47f, 0.20f, 2.64f},
                                   {0.0f, 0.20f, 3.5f}};
  int compared = 0;
  for (const cv::Mat* img : {&frame_.bgr, &noise}) {
    for (const auto& c : spots) {
      const pdt::PersonWindow w = windowOnPclFloor(c, 1.75f);
      const cv::Mat crop = pdt::extractWindowRegion(*img, w, 1.0f, {64, 128}, p.top_margin,
                                                    p.body_height, 0);
      ASSERT_FALSE(crop.empty());
      const double expected =
          std::max(detectMargin(models.ours, crop), detectMargin(models.inria, crop));
      const auto hit = both.classify(*img, w);
      ASSERT_TRUE(hit.has_value());
      EXPECT_NEAR(hit->score, expected, 1e-4);
      ++compared;
    }
  }
  EXPECT_EQ(compared, 6);
}

// own_model_only: our SVM passed hit_threshold and OpenCV's default model did not, on the
// one window scored (the shipped kBoth pairing and threshold), checked against each model's
// own cv::HOGDescriptor::detect margin on windows across the real frame's people and room.
TEST_F(RealFrame, OwnModelOnlyMeansOursPassedAndTheDefaultDidNot) {
  pdt::HogParams p = pdt_test::shippedConfig().detector.hog;
  ASSERT_EQ(p.model, pdt::HogModel::kBoth) << "the shipped config pairs both models";
  p.seated_model_path.clear();
  p.scales = {1.0f};
  p.stop_at_first_hit = false;
  const pdt::HogClassifier both(p);
  const TwoModels models(p.model_path);
  int own_only = 0, other = 0;
  for (int n = 0; n < 25 * 4 * 2; ++n) {
    const float x = -1.2f + 0.1f * static_cast<float>(n % 25);
    const float z = 2.0f + 0.4f * static_cast<float>(n / 25 % 4);
    const float height = n < 100 ? 1.75f : 1.45f;
    const pdt::PersonWindow w = windowOnPclFloor({x, 0.20f, z}, height);
    const cv::Mat crop = pdt::extractWindowRegion(frame_.bgr, w, 1.0f, {64, 128}, p.top_margin,
                                                  p.body_height, 0);
    ASSERT_FALSE(crop.empty());
    const double margin[2] = {detectMargin(models.ours, crop), detectMargin(models.inria, crop)};
    const bool expected = margin[0] > p.hit_threshold && margin[1] <= p.hit_threshold;
    const auto hit = both.classify(frame_.bgr, w);
    ASSERT_TRUE(hit.has_value());
    EXPECT_EQ(hit->own_model_only, expected)
        << "x=" << x << " z=" << z << " ours " << margin[0] << " default " << margin[1];
    ++(expected ? own_only : other);
  }
  std::printf("windows our SVM alone passes: %d, others: %d\n", own_only, other);
  EXPECT_GT(own_only, 0) << "no window tells the flag apart from a plain hit";
  EXPECT_GT(other, 0);
  // The default model alone never sets it.
  pdt::HogParams inria_p = p;
  inria_p.model = pdt::HogModel::kOpenCvDefault;
  const pdt::HogClassifier inria_only(inria_p);
  for (float x = -1.2f; x <= 1.2f; x += 0.3f) {
    EXPECT_FALSE(inria_only.classify(frame_.bgr, windowOnPclFloor({x, 0.2f, 2.4f}, 1.75f))
                     ->own_model_only);
  }
}

// other_scales_min_score: below it at the first scale, the other scales are not tried (the
// best is then the first scale's window); above it they are, as without the key.
TEST_F(RealFrame, OtherScalesOnlyAboveTheirMinimum) {
  pdt::HogParams p;
  p.stop_at_first_hit = false;
  const pdt::HogClassifier every_scale(p);
  pdt::HogParams first_only_p = p;
  first_only_p.scales = {p.scales.front()};
  const pdt::HogClassifier first_only(first_only_p);
  cv::Mat noise(480, 640, CV_8UC3);
  cv::RNG rng(11);
  rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(128), cv::Scalar::all(40));
  const pdt::PersonWindow w = windowOnPclFloor({0.0f, 0.20f, 3.5f}, 1.75f);
  const auto first = first_only.classify(noise, w);
  const auto all = every_scale.classify(noise, w);
  ASSERT_TRUE(first && all);
  ASSERT_GT(all->score, first->score) << "another scale must score higher for this test";
  pdt::HogParams skip_p = p;
  skip_p.other_scales_min_score = first->score + 0.01;
  EXPECT_EQ(pdt::HogClassifier(skip_p).classify(noise, w)->score, first->score);
  skip_p.other_scales_min_score = first->score - 0.01;
  EXPECT_EQ(pdt::HogClassifier(skip_p).classify(noise, w)->score, all->score);
}

}  // namespace

// The seated model (shipped config) scores a window only when the caller says the blob is
// at a seated height; then the score is the larger of the person models' margin and the
// seated margin shifted so that seated_hit_threshold lands on hit_threshold, and `seated`
// says that only the seated model made the window a person.
TEST_F(RealFrame, SeatedModelScoresOnlySeatedBlobsOnItsOwnThreshold) {
  const pdt::HogParams shipped = pdt_test::shippedConfig().detector.hog;
  ASSERT_FALSE(shipped.seated_model_path.empty()) << "the shipped config has no seated model";
  pdt::HogParams p = shipped;
  p.scales = {1.0f};
  p.stop_at_first_hit = false;
  const pdt::HogClassifier with_seated(p);
  pdt::HogParams without_p = p;
  without_p.seated_model_path.clear();
  const pdt::HogClassifier without(without_p);
  cv::HOGDescriptor seated;
  pdt::loadHogModel(p.seated_model_path, seated);
  cv::Mat noise(480, 640, CV_8UC3);
  cv::RNG rng(5);
  rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(128), cv::Scalar::all(40));
  int compared = 0;
  for (const cv::Mat* img : {&frame_.bgr, &noise}) {
    for (const Eigen::Vector3f& c :
         {Eigen::Vector3f(-0.92f, 0.20f, 2.17f), Eigen::Vector3f(0.0f, 0.2f, 3.5f)}) {
      const pdt::PersonWindow w = windowOnPclFloor(c, 1.30f);
      const auto base = without.classify(*img, w);
      ASSERT_TRUE(base.has_value());
      const auto standing = with_seated.classify(*img, w, false);
      EXPECT_EQ(standing->score, base->score);
      EXPECT_FALSE(standing->seated);
      const cv::Mat crop = pdt::extractWindowRegion(*img, w, 1.0f, {64, 128}, p.top_margin,
                                                    p.body_height, 0);
      const double shifted =
          detectMargin(seated, crop) - p.seated_hit_threshold + p.hit_threshold;
      const auto sitting = with_seated.classify(*img, w, true);
      EXPECT_NEAR(sitting->score, std::max(base->score, shifted), 1e-4);
      EXPECT_EQ(sitting->seated, shifted > base->score && base->score <= p.hit_threshold);
      ++compared;
    }
  }
  EXPECT_EQ(compared, 4);
}

TEST(HogModelFile, SeatedModelNeedsOneWindowPerScale) {
  pdt::HogParams p = pdt_test::shippedConfig().detector.hog;
  p.search_strides = 1;
  EXPECT_THROW(pdt::HogClassifier c(p), std::invalid_argument);
}

// The depth code (pdt_hog.window.depth_code mirrors it): disparity between the model's near
// and far, 0 where there is no reading.
TEST(HogDepthCode, DisparityBetweenNearAndFar) {
  const pdt::DepthCode code{0.5f, 8.0f, 0.3f};
  cv::Mat depth(1, 7, CV_32FC1);
  const float z[] = {0.4f, 0.5f, 2.0f, 8.0f, 10.0f, 0.2f, NAN};
  for (int i = 0; i < 7; ++i) depth.at<float>(0, i) = z[i];
  cv::Mat out;
  pdt::codeDepth(depth, code, out);
  ASSERT_EQ(out.type(), CV_8UC1);
  const int at_2m = static_cast<int>((0.5f - 0.125f) * 255.0f / (2.0f - 0.125f));  // 51
  const int expected[] = {255, 255, at_2m, 0, 0, 0, 0};
  for (int i = 0; i < 7; ++i) EXPECT_EQ(out.at<uchar>(0, i), expected[i]) << "z " << z[i];
}

// The shipped config with the depth model switched on: the shipped config leaves it off
// (README, "Real frames", the depth model), but its threshold is the one the model would run with.
namespace {

pdt::HogParams withDepthModel() {
  pdt::HogParams p = pdt_test::shippedConfig().detector.hog;
  EXPECT_TRUE(p.depth_model_path.empty()) << "the shipped config now has a depth model";
  p.depth_model_path = repoFile("models/hog_svm_depth.yml");
  return p;
}

}  // namespace

// A model file says what image it was trained on; a slot refuses the other kind.
TEST(HogModelFile, DepthAndColourModelsAreNotInterchangeable) {
  const pdt::HogParams shipped = withDepthModel();
  cv::HOGDescriptor hog;
  EXPECT_THROW(pdt::loadHogModel(shipped.depth_model_path, hog), std::runtime_error);
  pdt::DepthCode code;
  EXPECT_THROW(pdt::loadHogModel(shipped.model_path, hog, &code), std::runtime_error);
  code = {};
  pdt::loadHogModel(shipped.depth_model_path, hog, &code);
  EXPECT_GT(code.far, code.near);
  pdt::HogParams swapped = shipped;
  swapped.depth_model_path = shipped.model_path;
  EXPECT_THROW(pdt::HogClassifier c(swapped), std::runtime_error);
}

// classifyDepth codes only the pixels the window reads; its margin must be the one of the
// whole frame coded and then cut, as train_hog_svm.py --cue depth cuts its samples (windows
// inside the frame and cut by its borders).
TEST_F(RealFrame, DepthModelScoresTheWindowOfTheCodedFrame) {
  const pdt::HogParams p = withDepthModel();
  const pdt::HogClassifier hog(p);
  ASSERT_TRUE(hog.hasDepthModel());
  pdt::DepthCode code;
  cv::HOGDescriptor depth_hog;
  pdt::loadHogModel(p.depth_model_path, depth_hog, &code);
  cv::Mat coded;
  pdt::codeDepth(frame_.depth, code, coded);
  int compared = 0;
  for (const Eigen::Vector3f& c : {Eigen::Vector3f(-0.92f, 0.20f, 2.17f),
                                   Eigen::Vector3f(0.47f, 0.20f, 2.64f),
                                   Eigen::Vector3f(-1.2f, 0.3f, 1.4f),  // cut by the left edge
                                   Eigen::Vector3f(0.0f, 0.2f, 3.5f)}) {
    const pdt::PersonWindow w = windowOnPclFloor(c, 1.75f);
    const auto hit = hog.classifyDepth(frame_.depth, w);
    ASSERT_TRUE(hit.has_value());
    EXPECT_TRUE(hit->by_depth);
    const cv::Mat crop = pdt::extractWindowRegion(coded, w, p.scales.front(), {64, 128},
                                                  p.top_margin, p.body_height, 0);
    const double margin = detectMargin(depth_hog, crop);
    EXPECT_NEAR(hit->score, margin - p.depth_hit_threshold + p.hit_threshold, 1e-4);
    EXPECT_EQ(hit->person, margin > p.depth_hit_threshold);
    ++compared;
  }
  EXPECT_EQ(compared, 4);
  // No depth image, no depth score (the caller keeps the colour models' verdict).
  EXPECT_FALSE(hog.classifyDepth(frame_.bgr, windowOnPclFloor({0.0f, 0.2f, 3.5f}, 1.75f)));
}
