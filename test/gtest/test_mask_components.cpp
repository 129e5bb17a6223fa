// maskComponents (mask_components.h) against cv::connectedComponents with 8-connectivity:
// the same components (a one-to-one map between the two labellings), numbered in raster
// order of their first pixels, on random masks of every density, diagonal-only contacts,
// runs across the 16-byte steps, views into larger images and empty or full masks.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <map>
#include <string>

#include "pdt/core/mask_components.h"

namespace {

void expectSameComponents(const cv::Mat& mask, const std::string& what) {
  pdt::MaskComponentsScratch scratch;
  cv::Mat ours, theirs;
  const int n = pdt::maskComponents(mask, ours, scratch);
  const int expected = cv::connectedComponents(mask, theirs, 8, CV_32S);
  ASSERT_EQ(n, expected) << what;
  ASSERT_EQ(ours.size(), mask.size()) << what;
  std::map<int, int> to_theirs, to_ours;
  int next = 1;  // raster order of first pixels
  for (int r = 0; r < mask.rows; ++r) {
    for (int c = 0; c < mask.cols; ++c) {
      const int a = ours.at<int>(r, c), b = theirs.at<int>(r, c);
      ASSERT_EQ(a == 0, mask.at<uchar>(r, c) == 0) << what << " at " << r << "," << c;
      if (a == 0) continue;
      if (!to_theirs.count(a)) {
        ASSERT_EQ(a, next++) << what << ": numbered out of raster order";
        ASSERT_FALSE(to_ours.count(b)) << what << ": two of ours are one of theirs";
        to_theirs[a] = b;
        to_ours[b] = a;
      }
      ASSERT_EQ(to_theirs[a], b) << what << ": one of ours is two of theirs at " << r << ","
                                 << c;
    }
  }
}

}  // namespace

TEST(MaskComponents, SameComponentsAsOpenCv) {
  cv::RNG rng(3);
  for (const double density : {0.02, 0.3, 0.5, 0.7, 0.95}) {
    for (const cv::Size size : {cv::Size(1, 1), cv::Size(17, 1), cv::Size(1, 23),
                                cv::Size(33, 20), cv::Size(160, 120)}) {
      cv::Mat noise(size, CV_32F), mask;
      rng.fill(noise, cv::RNG::UNIFORM, 0.0, 1.0);
      mask = noise < density;  // 255 / 0
      expectSameComponents(mask, "density " + std::to_string(density) + " size " +
                                     std::to_string(size.width) + "x" +
                                     std::to_string(size.height));
    }
  }
  // Blobs with long runs, as a wall's inliers are, and values other than 255.
  cv::Mat blobs(120, 200, CV_8UC1, cv::Scalar(0));
  for (int i = 0; i < 25; ++i) {
    cv::ellipse(blobs, cv::Point(rng.uniform(0, 200), rng.uniform(0, 120)),
                cv::Size(rng.uniform(2, 40), rng.uniform(2, 20)), rng.uniform(0, 180), 0, 360,
                cv::Scalar(rng.uniform(1, 256)), -1);
  }
  expectSameComponents(blobs, "ellipses");
}

TEST(MaskComponents, DiagonalContactsJoin) {
  cv::Mat checker(40, 41, CV_8UC1);
  for (int r = 0; r < checker.rows; ++r) {
    for (int c = 0; c < checker.cols; ++c) checker.at<uchar>(r, c) = (r + c) % 2 ? 255 : 0;
  }
  expectSameComponents(checker, "checkerboard");
  cv::Mat stairs(20, 64, CV_8UC1, cv::Scalar(0));
  for (int r = 0; r < stairs.rows; ++r) {
    stairs(cv::Rect(3 * r, r, 3, 1)).setTo(255);  // each run starts right after the one above
  }
  expectSameComponents(stairs, "stairs");
}

TEST(MaskComponents, ViewsAndScratchReuse) {
  cv::RNG rng(8);
  cv::Mat big(100, 150, CV_8UC1);
  rng.fill(big, cv::RNG::UNIFORM, 0, 2);
  const cv::Mat view = big(cv::Rect(7, 5, 101, 60));
  expectSameComponents(view, "view");
  // Labels written into a view of a larger buffer, as findWalls reuses one.
  cv::Mat buffer(100, 150, CV_32SC1, cv::Scalar(-7));
  cv::Mat out = buffer(cv::Rect(7, 5, 101, 60));
  pdt::MaskComponentsScratch scratch;
  cv::Mat reference;
  for (int pass = 0; pass < 2; ++pass) {
    const int n = pdt::maskComponents(view, out, scratch);
    EXPECT_EQ(out.ptr<int>(0), buffer.ptr<int>(5) + 7);
    EXPECT_EQ(n, cv::connectedComponents(view, reference, 8, CV_32S));
  }
  EXPECT_EQ(buffer.at<int>(0, 0), -7);  // outside the view: untouched
  expectSameComponents(cv::Mat(30, 40, CV_8UC1, cv::Scalar(0)), "empty");
  expectSameComponents(cv::Mat(30, 40, CV_8UC1, cv::Scalar(1)), "full");
  EXPECT_THROW(pdt::maskComponents(cv::Mat(3, 3, CV_32F), out, scratch), std::invalid_argument);
}
