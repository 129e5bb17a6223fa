// The tracker's step on arbitrary detections, covariances, sizes, histograms, odometry and
// stamps (NaN, inf, huge values, time going backwards), shipped tracker.yaml. Whatever comes
// in, the tracks keep a finite state and a covariance that is still one.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "fuzz_common.h"
#include "pdt/core/tracker.h"

using namespace pdt;

namespace {

Detection detection(FuzzedDataProvider& in) {
  Detection d;
  // Mostly plausible positions (so that tracks form and live), sometimes anything.
  if (in.ConsumeBool()) {
    d.position = {in.ConsumeFloatingPointInRange<double>(-20.0, 20.0),
                  in.ConsumeFloatingPointInRange<double>(-20.0, 20.0)};
  } else {
    d.position = {fuzz::anyDouble(in), fuzz::anyDouble(in)};
  }
  if (in.ConsumeBool()) {
    Eigen::Matrix2d C;
    C << fuzz::anyDouble(in), fuzz::anyDouble(in), fuzz::anyDouble(in), fuzz::anyDouble(in);
    d.covariance = C;
  }
  if (in.ConsumeBool()) d.width = fuzz::anyDouble(in);
  if (in.ConsumeBool()) d.height = fuzz::anyDouble(in);
  d.extent = static_cast<BodyExtent>(in.ConsumeIntegralInRange(0, kBodyExtents - 1));
  if (in.ConsumeBool()) {
    d.histogram = cv::Mat(8, 8, CV_32F);
    for (int i = 0; i < 64; ++i) d.histogram.at<float>(i) = fuzz::anyFloat(in);
  }
  return d;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider in(data, size);
  static const bool verbose = std::getenv("PDT_FUZZ_VERBOSE") != nullptr;
  Tracker tracker(fuzz::shippedConfig().tracker);
  double t = 0.0;
  const int steps = in.ConsumeIntegralInRange(1, 40);
  for (int s = 0; s < steps && in.remaining_bytes() > 0; ++s) {
    // Mostly forward in time by a frame-like step; sometimes any stamp at all.
    t = in.ConsumeBool() ? t + in.ConsumeFloatingPointInRange<double>(0.0, 0.5)
                         : fuzz::anyDouble(in);
    OdometryInput odom;
    odom.valid = in.ConsumeBool();
    if (in.ConsumeBool()) {
      odom.pose = {in.ConsumeFloatingPointInRange<double>(-50.0, 50.0),
                   in.ConsumeFloatingPointInRange<double>(-50.0, 50.0),
                   in.ConsumeFloatingPointInRange<double>(-7.0, 7.0)};
    } else {
      odom.pose = {fuzz::anyDouble(in), fuzz::anyDouble(in), fuzz::anyDouble(in)};
    }
    std::vector<Detection> dets(in.ConsumeIntegralInRange(0, 6));
    for (Detection& d : dets) d = detection(in);
    if (verbose) {  // triage: what the finding fed the tracker
      std::fprintf(stderr, "step %d t=%g odom %d (%g %g %g)\n", s, t, odom.valid, odom.pose.x,
                   odom.pose.y, odom.pose.yaw);
      for (const Detection& d : dets) {
        std::fprintf(stderr, "  det (%g %g) cov %d w %g h %g\n", d.position.x(),
                     d.position.y(), d.covariance.has_value(), d.width, d.height);
        if (d.covariance) {
          const Eigen::Matrix2d& C = *d.covariance;
          std::fprintf(stderr, "    C %g %g %g %g\n", C(0, 0), C(0, 1), C(1, 0), C(1, 1));
        }
      }
    }
    tracker.step(t, odom, dets);
    if (verbose) {
      for (const Track& tr : tracker.tracks()) {
        std::fprintf(stderr, "  track %u x (%g %g %g %g) P00 %g P11 %g\n", tr.id, tr.kf.x(0),
                     tr.kf.x(1), tr.kf.x(2), tr.kf.x(3), tr.kf.P(0, 0), tr.kf.P(1, 1));
      }
    }
    for (const Track& tr : tracker.tracks()) {
      PDT_FUZZ_CHECK(tr.kf.x.allFinite());
      PDT_FUZZ_CHECK(tr.kf.P.allFinite());
      PDT_FUZZ_CHECK(tr.kf.P(0, 0) >= 0.0 && tr.kf.P(1, 1) >= 0.0);
    }
  }
  return 0;
}
