// Test helper: one real organized Kinect frame from a PCD file, as the depth image (CV_32FC1
// metres, NaN invalid) and BGR image the pipeline would get. The frames in
// ../shared/data/real come from PointCloudLibrary/pcl (BSD-3-Clause); see
// /work/shared/data/README.md. They are read in place, never copied into this repository.
#pragma once

#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <opencv2/core.hpp>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <sys/stat.h>

namespace pdt_test {

// Folder of the shared data: env PDT_SHARED_DATA if set, else the build-time path.
inline std::string sharedDataDir() {
  if (const char* env = std::getenv("PDT_SHARED_DATA")) return env;
#ifdef PDT_SHARED_DATA_DIR
  return PDT_SHARED_DATA_DIR;
#else
  return "";
#endif
}

// Shared data missing: under CI (the README's test command sets CI) the test fails, else
// it is skipped. Use as `if (!found) PDT_REQUIRE_SHARED_DATA("what is missing");`.
#define PDT_REQUIRE_SHARED_DATA(what)                                      \
  do {                                                                      \
    if (std::getenv("CI")) GTEST_FAIL() << (what) << " (set PDT_SHARED_DATA)"; \
    GTEST_SKIP() << (what) << " (set PDT_SHARED_DATA)";                     \
  } while (0)

inline bool fileExists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

struct PcdFrame {
  cv::Mat depth;  // CV_32FC1, metres along the optical axis, NaN invalid
  cv::Mat bgr;    // CV_8UC3
};

// False if the file is missing or not an organized cloud.
inline bool loadPcdFrame(const std::string& path, PcdFrame& frame) {
  if (!fileExists(path)) return false;
  pcl::PointCloud<pcl::PointXYZRGBA> cloud;
  if (pcl::io::loadPCDFile(path, cloud) != 0 || cloud.height <= 1) return false;
  const int rows = static_cast<int>(cloud.height), cols = static_cast<int>(cloud.width);
  frame.depth.create(rows, cols, CV_32FC1);
  frame.bgr.create(rows, cols, CV_8UC3);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const pcl::PointXYZRGBA& p = cloud.at(c, r);
      frame.depth.at<float>(r, c) =
          std::isfinite(p.z) && p.z > 0.0f ? p.z : std::numeric_limits<float>::quiet_NaN();
      frame.bgr.at<cv::Vec3b>(r, c) = cv::Vec3b(p.b, p.g, p.r);
    }
  }
  return true;
}

}  // namespace pdt_test
