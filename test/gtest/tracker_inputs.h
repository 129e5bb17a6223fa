// Tracker inputs the tracker gtests build by hand: an adult-sized detection at a place and
// odometry of a robot that stands still.
#pragma once

#include <opencv2/core.hpp>

#include "pdt/core/tracker.h"

namespace pdt_test {

inline pdt::Detection detectionAt(double x, double y, const cv::Mat& histogram = cv::Mat(),
                                  bool verified = true) {
  pdt::Detection d;
  d.position = {x, y};
  d.width = 0.5;
  d.height = 1.75;
  d.histogram = histogram;
  d.verified = verified;
  return d;
}

// `ahead`: how far past the newest odometry message the pose is (OdometryInput::ahead).
inline pdt::OdometryInput stillOdometry(double ahead = 0.0) {
  pdt::OdometryInput o;
  o.valid = true;
  o.ahead = ahead;
  return o;
}

}  // namespace pdt_test
