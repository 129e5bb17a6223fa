// Integer-factor box averaging of a colour image: the same pixels as cv::resize with
// INTER_AREA at an exact integer factor, at a fifth to a sixth of its cost for factors 3-6
// (64x128 windows' worth, one core).
// OpenCV 4.6 vectorises that path only for factor 2; the HOG window extraction
// (hog_classifier.cpp) averages people 1.5-4 m away by 3-8, and was a fifth of the
// detector's time on a real five-person frame (perf, python/pdt detect on five_people.pcd).
#pragma once

#include <opencv2/core.hpp>

namespace pdt {

// `dst` = the n x n block means of `src` (rounded as OpenCV rounds), size src / n rounded
// down; the last src.cols % n columns and src.rows % n rows are not read. CV_8UC3 with
// 3 <= n <= 16 takes the fast path, anything else goes to cv::resize(INTER_AREA).
void boxAverage(const cv::Mat& src, int n, cv::Mat& dst);

}  // namespace pdt
