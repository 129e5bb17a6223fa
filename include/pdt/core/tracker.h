// Multi-person Kalman tracker (the paper's section 3.3 and beyond): per frame, compensate
// the robot's ego-motion, predict every track with a constant-velocity model, associate the
// detections (paper: greedy nearest; ours: Hungarian on a Mahalanobis/size/appearance cost),
// update, and run the track lifecycle (N-of-M confirmation, coasting, re-identification of a
// person who left the field of view and came back within `reid_window`).
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "pdt/core/ego_motion.h"
#include "pdt/core/kalman_track.h"
#include "pdt/core/reid_gallery.h"
#include "pdt/core/sensor_model.h"
#include "pdt/core/track_matching.h"
#include "pdt/core/track_types.h"

namespace pdt {

struct LifecycleParams {
  // A tentative track is confirmed once it has confirm_hits hits within its first
  // confirm_window frames (default 4 of 5); there is deliberately no minimum speed, so
  // standing and sitting people get tracks. 4 rather than 3: with 2 clutter detections per
  // frame spread over the FOV, 3 of 5 confirmed ~6 false tracks per 1000 frames, 4 of 5
  // ~0.1 (simulated, 30 Hz); a person seen every frame is confirmed at the 4th frame.
  int confirm_hits = 4;
  int confirm_window = 5;          // frames, at most 32
  double tentative_timeout = 0.5;  // s unmatched after which a tentative track is dropped
  double confirmed_timeout = 2.0;  // s unmatched while predicted IN view -> deleted
  // s unmatched in total (out of view included) after which a confirmed track is deleted;
  // within it a returning person gets the same id (default 5).
  double reid_window = 5.0;
  // s, time constant of the velocity decay of an unmatched confirmed track (default 0.5),
  // so a lost walker's prediction stops about tau * v beyond the point where he was lost
  // and the ~0.2 m/s velocity noise of a standing person moves it by only ~0.1 m.
  double coast_velocity_tau = 0.5;
  // m: an unmatched detection this close to a track updated in the same frame is a
  // duplicate (two detector layers firing on one person), not a new person (default 0.3).
  double duplicate_distance = 0.3;
  // s: a confirmed track whose last classifier-confirmed update is at most this old may be
  // updated by an unverified depth blob (Detection::verified false) in its gate, after the
  // verified detections have been assigned, when the blob's colours would re-identify the
  // person (ReidParams::max_appearance_distance) and the track has ReidParams::min_hits
  // hits, the frames its colour model needs before the gallery trusts it (a false track
  // HOG started for a few frames on an object must not live on that object's blob). A
  // person half out of the image or turned away stays a blob of the right size where the
  // track predicts it while HOG and Haar miss them; the bound keeps a track from living on
  // a static object the person left (default 0 = off).
  double unverified_support_time = 0.0;
  // s: a confirmed track is reported as a person (Track::reported) while matched, and while
  // coasting until its last hit is this old: a person hidden for a moment behind another or
  // missed by the classifiers is still where the track predicts (default 0 = only tracks
  // matched in this frame).
  double report_coast_time = 0.0;
};

struct TrackerParams {
  AssociationParams association;
  LifecycleParams lifecycle;
  ReidParams reid;  // lost persons taken back by appearance and reach (reid_gallery.h)
  MotionModel motion;
  MeasurementNoise measurement;
  FieldOfView fov;
  OdometryNoise odometry_noise;
  bool ego_motion = true;         // compensate the robot's motion (off only for experiments)
  bool odometry_noise_enabled = true;  // add the increment's uncertainty to P
  // Use a detection's own covariance when it carries one (else the sensor model).
  bool use_detection_covariance = true;
  // An odometry increment faster than this (plus 0.1 m for jitter) since the last pose used
  // is not motion but a jump of the odometry frame (a relocalisation, a driver restart, a
  // corrupt message): it is not applied, and status().odometry_jump says so. m/s (default
  // 5: over three times a home robot's top speed). After an odometry outage the late
  // increment covers the whole outage, so the bound grows with it.
  double max_odometry_speed = 5.0;
  // A step more than this after the previous one cannot be predicted across: every track is
  // handed to the re-identification gallery and the tracks start afresh, ids counting on
  // (status().time_gap). s (default 10, twice reid_window; a dropped-out sensor, a paused bag).
  double max_time_gap = 10.0;
};

// The robot's odometry pose (base_link in odom) at the step's time; increments between
// successive valid poses give the ego-motion.
struct OdometryInput {
  Pose2D pose;
  bool valid = false;
  // s past the newest odometry message (the pose extrapolated or held; 0 = measured or
  // interpolated): a later message may still correct it.
  double ahead = 0.0;
};

class Tracker {
 public:
  explicit Tracker(const TrackerParams& params = TrackerParams());

  // One frame at `time` (s). A time not later than the previous accepted step is refused
  // (status().accepted == false, tracks unchanged); the caller decides whether to reset.
  // Detections with a non-finite position or covariance are skipped and counted.
  const std::vector<Track>& step(double time, const OdometryInput& odom,
                                 const std::vector<Detection>& detections);

  // The camera's view for the coming steps (from the detector's message: mounting, camera_info
  // and depth range), replacing params().fov; its margins are kept from params().
  void setFieldOfView(const FieldOfView& fov);

  // Drops every track, the lost persons and the time/odometry history; ids keep counting.
  void reset();

  const std::vector<Track>& tracks() const { return tracks_; }
  const ReidGallery& gallery() const { return gallery_; }
  const StepStatus& status() const { return status_; }
  const TrackerParams& params() const { return params_; }
  bool hasTime() const { return has_time_; }
  double lastTime() const { return last_time_; }

 private:
  void predictAll(double time, double dt, const OdometryInput& odom);
  std::vector<int> associate(const Eigen::MatrixXd& cost) const;
  void supportWithUnverified(const Eigen::MatrixXd& cost, const std::vector<Detection>& dets,
                             double time, std::vector<int>& assignment) const;
  void updateMatched(Track& t, const Detection& d, double time);
  void identifyConfirmed(Track& t, double time);
  void missUnmatched(Track& t, double dt);
  void createTracks(const std::vector<Detection>& dets, const std::vector<Eigen::Matrix2d>& R,
                    const std::vector<char>& used, double time);
  bool shouldDelete(const Track& t, double time) const;
  Eigen::Matrix2d measurementNoise(const Detection& d) const;

  TrackerParams params_;
  std::vector<Track> tracks_;
  std::vector<size_t> confirmed_now_;  // tracks confirmed in this step, identified after it
  ReidGallery gallery_;
  StepStatus status_;
  std::uint32_t next_id_ = 1;
  bool has_time_ = false;
  double last_time_ = 0.0;
  OdometryInput last_odom_;
  double last_odom_time_ = 0.0;  // s, the step that last_odom_ is the pose of
  // s, the last step whose ego-motion was not measured (no odometry, a jump, or a pose more
  // than kMaxOdometryAhead past the newest message); -inf = none.
  double last_unmeasured_ego_ = -std::numeric_limits<double>::infinity();
};

// A track's state in a fixed frame (e.g. odom, REP 105) given the robot's pose in it.
struct TrackInFrame {
  std::uint32_t id = 0;
  TrackState state = TrackState::kTentative;
  Eigen::Vector4d x = Eigen::Vector4d::Zero();
  Eigen::Matrix4d P = Eigen::Matrix4d::Identity();
};
TrackInFrame toFixedFrame(const Track& track, const Pose2D& robot_in_fixed);

// True if the detection can be used: a finite position within kMaxDetectionRange of
// base_link, and when given a finite positive-definite covariance with variances up to
// kMaxDetectionVariance. Farther or vaguer is no camera measurement, and the sensor model's
// fourth power of the distance would overflow.
constexpr double kMaxDetectionRange = 1000.0;    // m
constexpr double kMaxDetectionVariance = 1.0e4;  // m^2
bool isValidDetection(const Detection& d);

}  // namespace pdt
