// boxAverage must give the very bytes of cv::resize(INTER_AREA) at an integer factor: the
// HOG windows of scripts/train_hog_svm.py are made with OpenCV's, and the SVM and its
// threshold were fitted on those.
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "pdt/core/box_average.h"

using pdt::boxAverage;

namespace {

cv::Mat opencvArea(const cv::Mat& src, int n) {
  cv::Mat out;
  cv::resize(src(cv::Rect(0, 0, src.cols / n * n, src.rows / n * n)), out,
             cv::Size(src.cols / n, src.rows / n), 0, 0, cv::INTER_AREA);
  return out;
}

}  // namespace

TEST(BoxAverage, SameBytesAsOpenCvAreaForEveryFactor) {
  cv::RNG rng(7);
  cv::Mat image(480, 640, CV_8UC3);
  rng.fill(image, cv::RNG::UNIFORM, 0, 256);
  for (int n = 1; n <= 20; ++n) {
    // An ROI at an odd offset with sizes that are no multiple of n: a strided view, as
    // the window extraction passes it.
    const cv::Mat src = image(cv::Rect(37, 11, 301 + n, 419 - n));
    cv::Mat ours;
    boxAverage(src, n, ours);
    const cv::Mat theirs = opencvArea(src, n);
    ASSERT_EQ(ours.size(), theirs.size()) << "n " << n;
    ASSERT_EQ(ours.type(), theirs.type()) << "n " << n;
    EXPECT_EQ(cv::norm(ours, theirs, cv::NORM_INF), 0.0) << "n " << n;
  }
}

TEST(BoxAverage, SaturatedAndHalfwayValuesRoundAsOpenCv) {
  // All 255 (the uint16 column sums at their largest) and blocks whose mean is exactly
  // halfway between two bytes (cvRound rounds half to even).
  for (int n : {3, 4, 8, 16}) {
    cv::Mat white(16 * n, 16 * n, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::Mat ours;
    boxAverage(white, n, ours);
    EXPECT_EQ(cv::norm(ours, opencvArea(white, n), cv::NORM_INF), 0.0) << "n " << n;
    cv::Mat stripes(4 * n, 4 * n, CV_8UC3);
    for (int r = 0; r < stripes.rows; ++r) stripes.row(r).setTo(cv::Scalar::all(r % 2 ? 3 : 0));
    boxAverage(stripes, n, ours);
    EXPECT_EQ(cv::norm(ours, opencvArea(stripes, n), cv::NORM_INF), 0.0) << "n " << n;
  }
}

TEST(BoxAverage, OtherTypesAndTinyImagesFallBackOrComeOutEmpty) {
  cv::Mat grey(90, 60, CV_8UC1, cv::Scalar(9));
  cv::Mat out;
  boxAverage(grey, 3, out);
  EXPECT_EQ(out.size(), cv::Size(20, 30));
  EXPECT_EQ(out.type(), CV_8UC1);
  cv::Mat tiny(2, 2, CV_8UC3, cv::Scalar::all(1));
  boxAverage(tiny, 3, out);
  EXPECT_TRUE(out.empty());
  boxAverage(tiny, 0, out);
  EXPECT_TRUE(out.empty());
}
