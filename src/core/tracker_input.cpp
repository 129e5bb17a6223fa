#include "pdt/core/tracker_input.h"

#include <cmath>

namespace pdt {

Detection trackerInput(const PersonDetection& p) {
  Detection d;
  d.position = p.position_base.head<2>().cast<double>();
  const Eigen::Matrix2d C = p.covariance.topLeftCorner<2, 2>();
  if (C.allFinite() && C(0, 0) > 0.0 && C(1, 1) > 0.0 && C(0, 0) < 9999.0 && C(1, 1) < 9999.0) {
    d.covariance = C;
  }
  d.extent = p.extent;
  d.verified = p.layer != DetectorLayer::kDepth;
  const auto metric = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (metric(p.size.width)) d.width = p.size.width;
  if (metric(p.size.height)) d.height = p.size.height;
  if (p.appearance.type() == CV_32F && p.appearance.total() == 64 && p.appearance.isContinuous()) {
    d.histogram = p.appearance.reshape(1, 8).clone();
  }
  return d;
}

}  // namespace pdt
