// The camera's height, pitch and roll above the floor, filtered over time from a floor fit
// in every depth image and checked against the prior (tf, else the configured mounting).
//
// Why: a configured mounting is a guess that can be wrong (a real Kinect on another robot,
// a head that tilts), and a wrong floor silently breaks heights, HOG windows and ground
// points. The fit is what the sensor sees; the prior is only the starting point and the
// fallback when no floor is visible.
//
// State x = (h, pitch, roll): h in metres, angles in radians, each a random walk (suspension,
// a pan-tilt head), so P grows by q^2 dt between frames. A fit z is fused by the Kalman update
// with H = I:
//   S = P + R          (innovation covariance)
//   K = P S^-1         (gain)
//   x += K (z - x);  P = (I - K) P
// A fit whose innovation fails the chi-square gate is an outlier (a table top, a couch seat),
// unless `reinit_after` such fits in a row agree with each other: then the floor has moved
// (or the prior was wrong) and the state restarts at the fit.
//
// The first fit against the prior wins outright when they disagree (a wrong mounting must
// not cost frames). Whether it is also held through frames without a fit depends on where
// the prior came from (PriorKind): against a measured prior (tf) a lone overruling fit is
// held only once a second fit agrees with it, since one stray fit on a far sloped surface
// must not replace the robot's own tf for hold_time; against a configured prior (camera.yaml,
// a generic guess) it is held as any fit.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <optional>
#include <string>

#include "pdt/core/camera.h"
#include "pdt/core/plane_fit.h"

namespace pdt {

struct FloorTrackerParams {
  // How far the prior is trusted, 1 sigma: height m (default 0.05), angles deg (default 3).
  float prior_sigma_height = 0.05f;
  float prior_sigma_angle_deg = 3.0f;
  // Noise of one frame's floor fit, 1 sigma (real Kinect noise is spatially correlated, so
  // this is far above residual / sqrt(inliers)): m (default 0.02), deg (default 1.0).
  float fit_sigma_height = 0.02f;
  float fit_sigma_angle_deg = 1.0f;
  // Random-walk drift of the true mounting: m / sqrt(s) (default 0.01), deg / sqrt(s) (0.5).
  float drift_height = 0.01f;
  float drift_angle_deg = 0.5f;
  // Chi-square gate on a 3-dof innovation (default 11.34: 99 %).
  float gate_chi2 = 11.34f;
  // Consecutive gated-out fits, agreeing with each other, that restart the state (default 3).
  int reinit_after = 3;
  // Without a floor fit, the last estimate is kept this long, then the prior (default 10 s).
  double hold_time = 10.0;
};

// Camera pose relative to the floor. pitch > 0 looks down; roll > 0 turns the image
// clockwise as seen by the camera (the up vector leans towards +x in the optical frame).
struct FloorPose {
  float height = 0.0f;  // m
  float pitch = 0.0f;   // rad
  float roll = 0.0f;    // rad
};

// Where a prior comes from: tf measures this robot's mounting; camera.yaml's mounting is a
// guess that may belong to another robot.
enum class PriorKind { kConfigured, kMeasured };

FloorPose floorPoseFromPlane(const FloorPlane& plane);
FloorPlane planeFromFloorPose(const FloorPose& pose);

enum class FloorTrackSource {
  kNone,    // no prior and no floor seen yet
  kPrior,   // no (recent) floor fit: the prior
  kFitted,  // fused from this frame's fit
  kHeld,    // no fit this frame: the last fused estimate, within hold_time
};

// none | prior | fitted | held (frames.csv, diagnostics, the Python API).
const char* floorSourceName(FloorTrackSource s);

struct FloorTrackStatus {
  FloorTrackSource source = FloorTrackSource::kNone;
  FloorPose pose;                       // the estimate in use
  Eigen::Vector3f sigma = Eigen::Vector3f::Zero();  // its 1-sigma (m, rad, rad)
  bool has_prior = false;
  FloorPose prior;
  // The estimate minus the prior, and whether that exceeds the noise (chi-square gate on
  // P + prior covariance). Only meaningful when has_prior.
  FloorPose prior_error;
  bool prior_disagrees = false;
  bool fit_used = false;      // this frame's fit went into the estimate
  bool fit_rejected = false;  // this frame had a fit, gated out as an outlier
  int fits = 0;               // fits fused so far
};

class FloorTracker {
 public:
  explicit FloorTracker(const FloorTrackerParams& params = {});

  // One frame at time `stamp` (s; a time jump backwards restarts from the prior). `prior`:
  // the floor implied by tf / the configured mounting, if any, and `kind`, where it came
  // from. `fit`: this frame's floor fit. Returns the status; status().pose is the floor to
  // use unless source is kNone.
  const FloorTrackStatus& update(double stamp, const std::optional<FloorPlane>& prior,
                                 const std::optional<FloorPlane>& fit,
                                 PriorKind kind = PriorKind::kConfigured);

  const FloorTrackStatus& status() const { return status_; }
  void reset();

 private:
  using Vec3 = Eigen::Vector3f;
  using Mat3 = Eigen::Matrix3f;
  void startFrom(const Vec3& x, const Mat3& P, FloorTrackSource source, double stamp);
  void comparePrior();

  FloorTrackerParams params_;
  Mat3 R_, P0_;           // fit and prior covariances
  Vec3 x_ = Vec3::Zero();
  Mat3 P_ = Mat3::Identity();
  std::optional<Vec3> prior_;
  bool initialised_ = false;
  bool from_fits_ = false;  // the state came from fits (not the prior alone)
  // True while the state rests on one fit that overruled a measured prior and no other fit
  // has agreed with it yet: such a state is not held when the next frame has no fit.
  bool lone_fit_ = false;
  double last_stamp_ = 0.0;
  double last_fit_stamp_ = 0.0;
  int rejected_in_row_ = 0;
  Vec3 last_rejected_ = Vec3::Zero();
  FloorTrackStatus status_;
};

// One line for logs: the estimate against the prior, e.g. "camera height 1.27 m (prior 1.10,
// +0.17), pitch 4.4 deg (prior 10.0, -5.6), roll 0.3 deg (prior 0.0, +0.3)".
std::string describeFloorVsPrior(const FloorTrackStatus& status);

// The floor a frame should use, as the depth stages consume it (see FloorSource).
FloorEstimate floorEstimateFrom(const FloorTrackStatus& status, int inliers);

// base_link <- optical for a prior mounting corrected to a floor estimate: the prior's x, y
// and yaw, the floor's height, pitch and roll (the smallest rotation that turns the prior's
// up vector into the floor normal). Without a prior: camera above the origin, no yaw.
Eigen::Isometry3f mountingOnFloor(const std::optional<Eigen::Isometry3f>& prior,
                                  const FloorPlane& floor);

}  // namespace pdt
