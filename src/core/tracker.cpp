#include "pdt/core/tracker.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <bitset>
#include <cmath>
#include <limits>

#include "pdt/core/association.h"
#include "pdt/core/track_matching.h"

namespace pdt {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool finitePose(const Pose2D& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw);
}

int hitsInWindow(const Track& t, int window) {
  const std::uint32_t mask = window >= 32 ? ~0u : ((1u << window) - 1u);
  return static_cast<int>(std::bitset<32>(t.hit_history & mask).count());
}

void blendSize(double& model, double sample, double rate) {
  if (!(std::isfinite(sample) && sample > 0.0)) return;
  model = std::isfinite(model) ? (1.0 - rate) * model + rate * sample : sample;
}

}  // namespace

bool isValidDetection(const Detection& d) {
  if (!d.position.allFinite() || !(d.position.norm() <= kMaxDetectionRange)) return false;
  if (!d.covariance) return true;
  const Eigen::Matrix2d& C = *d.covariance;
  if (!C.allFinite() || C.cwiseAbs().maxCoeff() > kMaxDetectionVariance) return false;
  const Eigen::LLT<Eigen::Matrix2d> llt(0.5 * (C + C.transpose()));
  return llt.info() == Eigen::Success;
}

Tracker::Tracker(const TrackerParams& params) : params_(params), gallery_(params.reid) {
  params_.lifecycle.confirm_window = std::clamp(params_.lifecycle.confirm_window, 1, 32);
  params_.lifecycle.confirm_hits =
      std::clamp(params_.lifecycle.confirm_hits, 1, params_.lifecycle.confirm_window);
}

void Tracker::setFieldOfView(const FieldOfView& fov) {
  const double margin_deg = params_.fov.margin_deg, margin_range = params_.fov.margin_range;
  params_.fov = fov;
  params_.fov.margin_deg = margin_deg;
  params_.fov.margin_range = margin_range;
}

void Tracker::reset() {
  tracks_.clear();
  gallery_.clear();
  has_time_ = false;
  last_odom_ = OdometryInput();
  last_unmeasured_ego_ = -std::numeric_limits<double>::infinity();
  status_ = StepStatus();
}

Eigen::Matrix2d Tracker::measurementNoise(const Detection& d) const {
  if (params_.use_detection_covariance && d.covariance) {
    return 0.5 * (*d.covariance + d.covariance->transpose());
  }
  return measurementCovariance(d.position, params_.fov.mount, params_.measurement);
}

const std::vector<Track>& Tracker::step(double time, const OdometryInput& odom,
                                        const std::vector<Detection>& detections) {
  if (!std::isfinite(time) || (has_time_ && !(time > last_time_))) {
    status_ = StepStatus();
    return tracks_;
  }
  status_ = StepStatus();
  status_.accepted = true;
  double dt = has_time_ ? time - last_time_ : 0.0;
  status_.dt = dt;
  if (dt > params_.max_time_gap) {
    status_.time_gap = true;
    status_.deleted = static_cast<int>(tracks_.size());
    for (const Track& t : tracks_) gallery_.remember(t);
    tracks_.clear();
    last_odom_ = OdometryInput();  // the robot moved by an unknown amount meanwhile
    dt = 0.0;
  }
  predictAll(time, dt, odom);

  std::vector<Detection> dets;
  std::vector<Eigen::Matrix2d> R;
  dets.reserve(detections.size());
  for (const Detection& d : detections) {
    if (!isValidDetection(d)) {
      ++status_.detections_rejected;
      continue;
    }
    dets.push_back(d);
    R.push_back(measurementNoise(d));
  }

  Eigen::MatrixXd cost = associationCost(tracks_, dets, R, time, params_.association);
  const Eigen::MatrixXd full_cost = cost;
  for (size_t j = 0; j < dets.size(); ++j) {
    if (!dets[j].verified) cost.col(static_cast<Eigen::Index>(j)).setConstant(kInf);
  }
  std::vector<int> assignment = associate(cost);
  supportWithUnverified(full_cost, dets, time, assignment);
  std::vector<char> used(dets.size(), 0);
  confirmed_now_.clear();
  for (size_t i = 0; i < tracks_.size(); ++i) {
    const int j = assignment[i];
    if (j >= 0 && tracks_[i].kf.update(dets[j].position, R[j], params_.motion)) {
      updateMatched(tracks_[i], dets[j], time);
      used[j] = 1;
    } else {
      missUnmatched(tracks_[i], dt);
    }
  }
  for (const size_t i : confirmed_now_) identifyConfirmed(tracks_[i], time);
  const size_t before = tracks_.size() + static_cast<size_t>(status_.deleted);
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(),
                               [&](const Track& t) {
                                 if (t.relinked) return true;
                                 if (!shouldDelete(t, time)) return false;
                                 gallery_.remember(t);
                                 return true;
                               }),
                tracks_.end());
  gallery_.expire(time);
  status_.deleted = static_cast<int>(before - tracks_.size());
  createTracks(dets, R, used, time);
  for (Track& t : tracks_) {
    t.reported = t.isConfirmed() && time - t.last_hit <= params_.lifecycle.report_coast_time;
  }

  has_time_ = true;
  last_time_ = time;
  // The last VALID pose is kept: once odometry returns, the increment from it covers the
  // frames predicted without ego-motion, so their motion is still compensated (late).
  if (odom.valid && !status_.odometry_jump && finitePose(odom.pose)) {
    last_odom_ = odom;
    last_odom_time_ = time;
  }
  return tracks_;
}

void Tracker::supportWithUnverified(const Eigen::MatrixXd& cost,
                                    const std::vector<Detection>& dets, double time,
                                    std::vector<int>& assignment) const {
  const double support = params_.lifecycle.unverified_support_time;
  if (!(support > 0.0)) return;
  std::vector<int> rows, cols;
  for (size_t i = 0; i < tracks_.size(); ++i) {
    const Track& t = tracks_[i];
    if (assignment[i] < 0 && t.isConfirmed() && t.hits >= params_.reid.min_hits &&
        time - t.last_verified <= support) {
      rows.push_back(static_cast<int>(i));
    }
  }
  for (size_t j = 0; j < dets.size(); ++j) {
    if (!dets[j].verified) cols.push_back(static_cast<int>(j));
  }
  if (rows.empty() || cols.empty()) return;
  // A blob carries the track's identity only when its colours would re-identify the person
  // (the gallery's bar, stricter than the association's appearance gate); no colours, no
  // support.
  const double max_app = params_.reid.max_appearance_distance;
  Eigen::MatrixXd sub(rows.size(), cols.size());
  for (size_t r = 0; r < rows.size(); ++r) {
    for (size_t c = 0; c < cols.size(); ++c) {
      const double app = appearanceDistance(tracks_[rows[r]].histogram, dets[cols[c]].histogram);
      sub(r, c) = app <= max_app ? cost(rows[r], cols[c]) : kInf;
    }
  }
  const std::vector<int> a = solveAssignment(sub, unassignedCost(params_.association));
  for (size_t r = 0; r < rows.size(); ++r) {
    if (a[r] >= 0) assignment[rows[r]] = cols[a[r]];
  }
}

std::vector<int> Tracker::associate(const Eigen::MatrixXd& cost) const {
  if (params_.association.mode == AssociationMode::kPaper) return greedyAssignment(cost);
  const int n = static_cast<int>(cost.rows());
  const int m = static_cast<int>(cost.cols());
  std::vector<int> result(n, -1);
  std::vector<char> col_used(m, 0);
  const double unassigned = unassignedCost(params_.association);
  for (int stage = 0; stage < 3; ++stage) {
    std::vector<int> rows, cols;
    for (int i = 0; i < n; ++i) {
      const Track& t = tracks_[i];
      const int s = !t.isConfirmed() ? 2 : t.misses == 0 ? 0 : 1;
      if (s == stage) rows.push_back(i);
    }
    for (int j = 0; j < m; ++j) {
      if (!col_used[j]) cols.push_back(j);
    }
    if (rows.empty() || cols.empty()) continue;
    Eigen::MatrixXd sub(rows.size(), cols.size());
    for (size_t r = 0; r < rows.size(); ++r) {
      for (size_t c = 0; c < cols.size(); ++c) sub(r, c) = cost(rows[r], cols[c]);
    }
    const std::vector<int> a = solveAssignment(sub, unassigned);
    for (size_t r = 0; r < rows.size(); ++r) {
      if (a[r] < 0) continue;
      result[rows[r]] = cols[a[r]];
      col_used[cols[a[r]]] = 1;
    }
  }
  return result;
}

void Tracker::predictAll(double time, double dt, const OdometryInput& odom) {
  OdometryIncrement u;
  if (params_.ego_motion && has_time_) {
    const bool usable = odom.valid && finitePose(odom.pose);
    status_.ego_motion_applied = usable && last_odom_.valid;
    status_.odometry_missing = !status_.ego_motion_applied;
    if (status_.ego_motion_applied) {
      u = odometryIncrement(last_odom_.pose, odom.pose);
      const double reach = 0.1 + params_.max_odometry_speed * (time - last_odom_time_);
      if (!(u.translation.norm() <= reach)) {
        // a frame jump: the tracks stay where they were in base_link; the next increment
        // is measured from the pose after the jump
        status_.odometry_jump = true;
        status_.ego_motion_applied = false;
        last_odom_ = odom;
        last_odom_time_ = time;
      }
    }
  }
  // Past a frame or two of a 15-30 Hz camera, an extrapolated or held pose is a guess that
  // the next odometry message corrects; normal odometry (>= 20 Hz) is never that far behind.
  constexpr double kMaxOdometryAhead = 0.1;
  if (params_.ego_motion && has_time_ &&
      (!status_.ego_motion_applied || !(odom.ahead <= kMaxOdometryAhead))) {
    last_unmeasured_ego_ = time;
  }
  if (status_.ego_motion_applied) gallery_.compensate(u);
  const OdometryNoise* noise = params_.odometry_noise_enabled ? &params_.odometry_noise : nullptr;
  for (Track& t : tracks_) {
    if (status_.ego_motion_applied) compensateEgoMotion(u, t.kf.x, t.kf.P, noise);
    if (dt > 0.0) {
      const bool coasting = t.isConfirmed() && t.misses > 0;
      t.kf.predict(dt, params_.motion, coasting ? params_.lifecycle.coast_velocity_tau : 0.0);
    }
    t.in_view = params_.fov.contains(t.kf.position());
    t.matched = false;
  }
}

void Tracker::updateMatched(Track& t, const Detection& d, double time) {
  const AssociationParams& a = params_.association;
  ++status_.matched;
  t.matched = true;
  ++t.hits;
  ++t.frames;
  t.misses = 0;
  t.last_hit = time;
  t.unseen_in_view = 0.0;
  t.hit_history = (t.hit_history << 1) | 1u;
  if (!d.verified) {  // only a confirmed track gets one; it must not teach the models
    t.state = TrackState::kConfirmed;
    return;
  }
  t.last_verified = time;
  blendSize(t.size(d.extent).width, d.width, a.model_rate);
  blendSize(t.size(d.extent).height, d.height, a.model_rate);
  blendHistogram(t.histogram, d.histogram, a.model_rate);
  const LifecycleParams& l = params_.lifecycle;
  if (t.isConfirmed() || hitsInWindow(t, l.confirm_window) >= l.confirm_hits) {
    // A new person is checked against the lost ones once, when confirmed (a tentative
    // track's colours are too few frames to trust), after every track has been updated.
    if (!t.isConfirmed()) confirmed_now_.push_back(static_cast<size_t>(&t - tracks_.data()));
    t.state = TrackState::kConfirmed;
  }
}

// The lost persons a newly confirmed track may be: the gallery's, and the confirmed tracks
// still coasting that have not been matched since this one began (one person cannot be two
// tracks at once) and whose colour model the gallery would keep.
void Tracker::identifyConfirmed(Track& t, double time) {
  // Unmeasured ego-motion since the new track began may have moved the old track off its
  // person, and the next odometry message would move it back: then it is no lost person.
  const bool relink = params_.reid.relink_coasting && last_unmeasured_ego_ < t.created;
  std::vector<LostPerson> coasting;
  for (const Track& o : tracks_) {
    if (!relink || &o == &t || o.matched || o.relinked || !o.isConfirmed() ||
        !(o.last_hit < t.created) || o.hits < params_.reid.min_hits || o.histogram.empty()) {
      continue;
    }
    coasting.push_back(lostPersonOf(o));
  }
  const auto id = gallery_.claim(t, time, coasting);
  if (!id) return;
  for (Track& o : tracks_) {
    if (&o != &t && o.id == *id) o.relinked = true;
  }
  t.id = *id;
  ++status_.reidentified;
}

void Tracker::missUnmatched(Track& t, double dt) {
  ++t.misses;
  ++t.frames;
  t.hit_history <<= 1;
  if (t.in_view) t.unseen_in_view += dt;
  if (t.isConfirmed()) t.state = TrackState::kCoasting;
}

bool Tracker::shouldDelete(const Track& t, double time) const {
  const LifecycleParams& l = params_.lifecycle;
  const double unmatched = time - t.last_hit;
  if (!t.isConfirmed()) {
    // Drop as soon as N of M can no longer be reached: isolated clutter dies in a few frames.
    const int remaining = std::max(l.confirm_window - t.frames, 0);
    return unmatched > l.tentative_timeout ||
           hitsInWindow(t, l.confirm_window) + remaining < l.confirm_hits;
  }
  return t.unseen_in_view > l.confirmed_timeout || unmatched > l.reid_window;
}

void Tracker::createTracks(const std::vector<Detection>& dets,
                           const std::vector<Eigen::Matrix2d>& R, const std::vector<char>& used,
                           double time) {
  const size_t existing = tracks_.size();
  for (size_t j = 0; j < dets.size(); ++j) {
    if (used[j] || !dets[j].verified) continue;
    bool duplicate = false;
    for (size_t i = 0; i < tracks_.size() && !duplicate; ++i) {
      const bool fresh = i >= existing || tracks_[i].matched;
      duplicate = fresh && (tracks_[i].kf.position() - dets[j].position).norm() <
                               params_.lifecycle.duplicate_distance;
    }
    if (duplicate) continue;
    Track t;
    t.id = next_id_++;
    t.kf = KalmanTrack(dets[j].position, R[j], params_.motion);
    t.created = t.last_hit = t.last_verified = time;
    t.hits = t.frames = 1;
    t.hit_history = 1u;
    t.matched = true;
    t.in_view = params_.fov.contains(dets[j].position);
    blendSize(t.size(dets[j].extent).width, dets[j].width, 1.0);
    blendSize(t.size(dets[j].extent).height, dets[j].height, 1.0);
    blendHistogram(t.histogram, dets[j].histogram, 1.0);
    if (params_.lifecycle.confirm_hits <= 1) t.state = TrackState::kConfirmed;
    tracks_.push_back(t);
    ++status_.created;
  }
}

TrackInFrame toFixedFrame(const Track& track, const Pose2D& robot_in_fixed) {
  TrackInFrame out;
  out.id = track.id;
  out.state = track.state;
  robotToFixedFrame(robot_in_fixed, track.kf.x, track.kf.P, out.x, out.P);
  return out;
}

}  // namespace pdt
