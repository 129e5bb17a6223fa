// /mbot_person_estimated_data follows the engaged person (issue 9): the nearest confirmed
// track at start, kept through a crossing although another person has more hits and passes
// nearer, and on deletion the nearest remaining confirmed track, not the one with most hits.
// TrackingSession is driven directly with detection messages, no master.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <functional>
#include <vector>

#include "pdt/ros/tracking_session.h"
#include "pdt/core/engaged_track.h"
#include "shipped_config.h"

namespace {

using pdt::DetectedPersonArray;
using pdt::Track;
using pdt::TrackingSession;
using pdt::TrackState;

constexpr double kDt = 1.0 / 30.0;

DetectedPersonArray frameAt(double t, const std::vector<Eigen::Vector2d>& people) {
  DetectedPersonArray msg;
  msg.header.stamp.fromSec(t);
  msg.header.frame_id = "base_link";
  for (const Eigen::Vector2d& p : people) {
    pdt::DetectedPerson d;
    d.position.x = p.x();
    d.position.y = p.y();
    d.body_width = 0.5f;  // metric size, so no box or camera depth is needed
    d.body_height = 1.7f;
    msg.detections.push_back(d);
  }
  return msg;
}

// The id of the track nearest `p` (each person's true position), 0 if none within 0.5 m.
std::uint32_t idNear(const TrackingSession& s, const Eigen::Vector2d& p) {
  for (const Track& t : s.tracker().tracks()) {
    if ((t.kf.position() - p).norm() < 0.5) return t.id;
  }
  return 0;
}

int hitsOf(const TrackingSession& s, std::uint32_t id) {
  const Track* t = pdt::findTrack(s.tracker().tracks(), id);
  return t != nullptr ? t->hits : -1;
}

Eigen::Vector2d lerp(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double f) {
  return a + (b - a) * f;
}

// Two sessions of the shipped config/tracker.yaml on the same frames:
// estimate_includes_coasting as shipped (on) and off.
struct Sessions {
  const pdt::PipelineConfig shipped = pdt_test::shippedConfig();
  TrackingSession with_coasting{shipped.tracker, shipped.node};
  TrackingSession without_coasting{shipped.tracker, [this] {
    pdt::TrackerNodeOptions o = shipped.node;
    o.estimate_includes_coasting = false;
    return o;
  }()};
  double t = 0.0;

  void step(const std::vector<Eigen::Vector2d>& people) {
    t += kDt;
    pdt::OdometryInput odom;  // the robot stands still at the odom origin
    odom.valid = true;
    ASSERT_EQ(with_coasting.process(frameAt(t, people), odom), pdt::FrameOutcome::kStepped);
    ASSERT_EQ(without_coasting.process(frameAt(t, people), odom), pdt::FrameOutcome::kStepped);
  }
};

double positionSd(const Track& t) { return std::sqrt(t.kf.P(0, 0) + t.kf.P(1, 1)); }

Eigen::Vector2d estimated(const TrackingSession& s, bool* found) {
  const auto e = s.estimate(std_msgs::Header());
  *found = e->foundperson;
  return Eigen::Vector2d(e->posePerson.pose.position.x, e->posePerson.pose.position.y);
}

TEST(TrackingSession, EstimateKeepsTheEngagedPersonThroughACrossingThenTheNearestRemaining) {
  const Eigen::Vector2d a(2.5, 0.6);                 // nearest at start, stands
  const Eigen::Vector2d b0(5.0, -1.0), b1(1.5, -0.4);  // walks in, ends nearer than a
  const Eigen::Vector2d c(6.0, 1.5);                 // farthest, seen every frame
  Sessions s;
  // a listed last: it gets the newest id, so neither creation order nor hits pick it. The
  // three stand past the engagement's start window (engage_settle_time), within which a
  // nearer person would take over: what follows is a crossing, not the start.
  ASSERT_LT(s.shipped.node.engagement.settle_time, 5.0);
  for (int i = 0; i < 10 || s.t < s.shipped.node.engagement.settle_time + kDt; ++i) {
    s.step({c, b0, a});
  }
  const std::uint32_t id_a = idNear(s.with_coasting, a);
  const std::uint32_t id_b = idNear(s.with_coasting, b0);
  const std::uint32_t id_c = idNear(s.with_coasting, c);
  ASSERT_NE(id_a, 0u);
  ASSERT_NE(id_b, 0u);
  ASSERT_NE(id_c, 0u);
  EXPECT_EQ(s.with_coasting.engagedId(), id_a) << "the nearest confirmed track at start";
  EXPECT_EQ(s.without_coasting.engagedId(), idNear(s.without_coasting, a));

  // b walks in front of a and ends 1 m nearer; a is missed every other frame (more hits for
  // b), b in 5 frames (so c ends with the most hits of all).
  const int walk = 60;
  int a_missed = 0;
  for (int i = 1; i <= walk; ++i) {
    const Eigen::Vector2d b = lerp(b0, b1, static_cast<double>(i) / walk);
    std::vector<Eigen::Vector2d> people{b, c};
    if (i % 2 == 0) people.push_back(a);
    if (i % 12 == 0) people.erase(people.begin());
    s.step(people);
    ASSERT_EQ(s.with_coasting.engagedId(), id_a) << "frame " << i << " of the crossing";
    bool found = false;
    const Eigen::Vector2d p = estimated(s.with_coasting, &found);
    ASSERT_TRUE(found);
    EXPECT_LT((p - a).norm(), 0.3) << "frame " << i;
    // Coasting not reported: a's missed frames say "not found" instead of reporting b.
    const Track* ta = pdt::findTrack(s.without_coasting.tracker().tracks(),
                                     s.without_coasting.engagedId());
    ASSERT_NE(ta, nullptr);
    estimated(s.without_coasting, &found);
    EXPECT_EQ(found, ta->state == TrackState::kConfirmed) << "frame " << i;
    a_missed += ta->state == TrackState::kCoasting ? 1 : 0;
  }
  EXPECT_GT(a_missed, 0) << "a coasted at least once";
  EXPECT_GT(hitsOf(s.with_coasting, id_b), hitsOf(s.with_coasting, id_a));
  EXPECT_LT(b1.norm(), a.norm());

  // a leaves the detections and is deleted (confirmed_timeout in view); until then the
  // engaged id stays a's. Then b (nearest) is engaged, although c has more hits.
  // With coasting on, a's prediction is the estimate while the tracker reports a
  // (report_coast_time), then "not found" until the deletion.
  bool deleted = false;
  int predicted = 0, unreported = 0;
  for (int i = 0; i < 120 && !deleted; ++i) {
    s.step({b1, c});
    const Track* ta = pdt::findTrack(s.with_coasting.tracker().tracks(), id_a);
    deleted = ta == nullptr;
    if (!deleted) {
      ASSERT_EQ(s.with_coasting.engagedId(), id_a);
      bool found = true;
      estimated(s.without_coasting, &found);
      EXPECT_FALSE(found) << "a coasts: not reported, and b is not reported instead";
      estimated(s.with_coasting, &found);
      EXPECT_EQ(found, ta->reported && positionSd(*ta) <= s.shipped.node.estimate_max_position_sd)
          << "frame " << i << " after a left";
      predicted += found ? 1 : 0;
      unreported += found ? 0 : 1;
    }
  }
  ASSERT_TRUE(deleted);
  EXPECT_GT(predicted, 0);
  EXPECT_GT(unreported, 0);
  // Deleted: the robot waits for a (engage_lost_wait; re-identification would bring a's id
  // back) and follows nobody else meanwhile. Then b, the nearest, although c has more hits.
  const double lost_at = s.t;
  const double wait = s.shipped.node.engagement.lost_wait;
  ASSERT_LT(wait, 120.0);
  while (s.t - lost_at < wait - 1.5 * kDt) {
    s.step({b1, c});
    ASSERT_EQ(s.with_coasting.engagedId(), 0u) << s.t - lost_at << " s after a was deleted";
    bool found = true;
    estimated(s.with_coasting, &found);
    ASSERT_FALSE(found) << "b is not reported in a's place";
  }
  for (int i = 0; i < 3; ++i) s.step({b1, c});
  EXPECT_GT(hitsOf(s.with_coasting, id_c), hitsOf(s.with_coasting, id_b));
  EXPECT_EQ(s.with_coasting.engagedId(), id_b);
  EXPECT_EQ(s.without_coasting.engagedId(), idNear(s.without_coasting, b1));
  bool found = false;
  EXPECT_LT((estimated(s.with_coasting, &found) - b1).norm(), 0.3);
  EXPECT_TRUE(found);
}

// A walker lost at 1 m/s: his coasting prediction is the estimate while the filter knows it
// to within estimate_max_position_sd (shipped 0.25 m), then "not found", although the
// tracker still reports the track (report_coast_time) and the estimate did with no limit.
TEST(TrackingSession, EstimateEndsWhenTheCoastingPositionIsTooUncertain) {
  const pdt::PipelineConfig shipped = pdt_test::shippedConfig();
  ASSERT_TRUE(std::isfinite(shipped.node.estimate_max_position_sd));
  pdt::TrackerNodeOptions unlimited = shipped.node;
  unlimited.estimate_max_position_sd = std::numeric_limits<double>::infinity();
  TrackingSession limited(shipped.tracker, shipped.node), open(shipped.tracker, unlimited);
  pdt::OdometryInput odom;
  odom.valid = true;
  double t = 0.0;
  auto step = [&](const std::vector<Eigen::Vector2d>& people) {
    t += kDt;
    ASSERT_EQ(limited.process(frameAt(t, people), odom), pdt::FrameOutcome::kStepped);
    ASSERT_EQ(open.process(frameAt(t, people), odom), pdt::FrameOutcome::kStepped);
  };
  for (int i = 0; i < 60; ++i) step({Eigen::Vector2d(3.0, -1.0 + i * kDt)});
  ASSERT_NE(limited.engagedId(), 0u);
  int found_coasting = 0, refused_while_reported = 0;
  for (int i = 0; i < 60; ++i) {
    step({});
    const Track* tr = pdt::findTrack(limited.tracker().tracks(), limited.engagedId());
    if (tr == nullptr) break;
    bool found = false, found_open = false;
    estimated(limited, &found);
    estimated(open, &found_open);
    EXPECT_EQ(found, found_open && positionSd(*tr) <= shipped.node.estimate_max_position_sd)
        << "frame " << i << " of coasting";
    found_coasting += found ? 1 : 0;
    refused_while_reported += tr->reported && !found ? 1 : 0;
  }
  EXPECT_GT(found_coasting, 0) << "a short gap is bridged";
  EXPECT_GT(refused_while_reported, 0) << "a long one is not reported as a position";
}

// The rule alone, on hand-made tracks.
Track track(std::uint32_t id, TrackState state, double x, double y, int hits = 10) {
  Track t;
  t.id = id;
  t.state = state;
  t.kf.x << x, y, 0.0, 0.0;
  t.hits = hits;
  return t;
}

TEST(EngagedTrack, NearestConfirmedWhenNobodyIsEngaged) {
  const std::vector<Track> tracks = {track(1, TrackState::kConfirmed, 4.0, 0.0, 50),
                                     track(2, TrackState::kTentative, 1.0, 0.0),
                                     track(3, TrackState::kCoasting, 1.5, 0.0),
                                     track(4, TrackState::kConfirmed, 2.0, -1.0, 5)};
  EXPECT_EQ(pdt::engagedTrackId(tracks, 0), 4u);
  EXPECT_EQ(pdt::engagedTrackId({}, 0), 0u);
  EXPECT_EQ(pdt::engagedTrackId({track(5, TrackState::kCoasting, 1.0, 0.0)}, 0), 0u)
      << "a coasting prediction is not engaged";
}

TEST(EngagedTrack, KeptWhileItExistsElseReengaged) {
  std::vector<Track> tracks = {track(1, TrackState::kConfirmed, 1.0, 0.0),
                               track(7, TrackState::kCoasting, 5.0, 0.0)};
  EXPECT_EQ(pdt::engagedTrackId(tracks, 7), 7u) << "coasting, farther: still engaged";
  tracks.erase(tracks.begin() + 1);
  EXPECT_EQ(pdt::engagedTrackId(tracks, 7), 1u) << "deleted: nearest confirmed";
  EXPECT_EQ(pdt::engagedTrackId({track(2, TrackState::kConfirmed, 2.0, 0.0),
                                 track(1, TrackState::kConfirmed, 0.0, 2.0)}, 0), 1u)
      << "equal distance: the older id";
}

TEST(EngagedTrack, ANearerPersonConfirmedAtStartTakesOverThenTheEngagementSettles) {
  pdt::EngagementParams p;
  p.settle_time = 2.0;
  p.switch_margin = 0.5;
  std::vector<Track> tracks = {track(1, TrackState::kConfirmed, 3.5, 1.0)};
  pdt::Engagement e = pdt::updateEngagement(tracks, {}, 10.0, p);
  ASSERT_EQ(e.id, 1u);
  EXPECT_DOUBLE_EQ(e.since, 10.0);
  // Confirmed 0.9 s later, 1.3 m nearer: the nearest person at start.
  tracks.push_back(track(2, TrackState::kConfirmed, 2.0, -0.8));
  e = pdt::updateEngagement(tracks, e, 10.9, p);
  EXPECT_EQ(e.id, 2u);
  EXPECT_DOUBLE_EQ(e.since, 10.0) << "the window is the engagement's, not restarted";
  // Within the window, but nearer by less than the margin: kept.
  tracks.push_back(track(3, TrackState::kConfirmed, 1.9, 0.0));
  EXPECT_EQ(pdt::updateEngagement(tracks, e, 11.0, p).id, 2u);
  // Past the window a much nearer person does not take over (a crossing).
  tracks.push_back(track(4, TrackState::kConfirmed, 0.8, 0.0));
  EXPECT_EQ(pdt::updateEngagement(tracks, e, 12.5, p).id, 2u);
  EXPECT_EQ(pdt::updateEngagement(tracks, e, 11.5, p).id, 4u);
  // A coasting track is not taken over from.
  tracks = {track(1, TrackState::kCoasting, 3.5, 1.0), track(5, TrackState::kCoasting, 1.0, 0.0)};
  EXPECT_EQ(pdt::updateEngagement(tracks, {1, 10.0}, 10.5, p).id, 1u)
      << "coasting tracks are never engaged by the rule";
}

TEST(EngagedTrack, ALostPersonIsWaitedForAndResumedWhenReidentified) {
  pdt::EngagementParams p;
  p.lost_wait = 5.0;
  const std::vector<Track> both = {track(1, TrackState::kConfirmed, 2.0, 0.0),
                                   track(2, TrackState::kConfirmed, 3.0, 1.0)};
  pdt::Engagement e = pdt::updateEngagement(both, {}, 0.0, p);
  ASSERT_EQ(e.id, 1u);
  const std::vector<Track> other = {track(2, TrackState::kConfirmed, 3.0, 1.0)};
  e = pdt::updateEngagement(other, e, 1.0, p);  // 1 deleted: nobody, not 2
  EXPECT_EQ(e.id, 0u);
  EXPECT_EQ(e.lost_id, 1u);
  e = pdt::updateEngagement(other, e, 5.9, p);
  EXPECT_EQ(e.id, 0u) << "still waiting 4.9 s after the loss";
  // Re-identified: the old id is back, and so is the engagement.
  pdt::Engagement back = pdt::updateEngagement(
      {track(2, TrackState::kConfirmed, 3.0, 1.0), track(1, TrackState::kTentative, 4.0, 0.0)},
      e, 5.9, p);
  EXPECT_EQ(back.id, 1u);
  EXPECT_EQ(back.lost_id, 0u);
  // Not back within the wait: the nearest confirmed person.
  e = pdt::updateEngagement(other, e, 6.0, p);
  EXPECT_EQ(e.id, 2u);
  EXPECT_EQ(e.lost_id, 0u);
  // Without a wait the nearest is engaged at once (the core default).
  EXPECT_EQ(pdt::engagedTrackId(other, 1), 2u);
}

TEST(EngagedTrack, ShippedConfigHasAStartWindowAndWaitsForALostPerson) {
  const pdt::PipelineConfig c = pdt_test::shippedConfig();
  EXPECT_GT(c.node.engagement.settle_time, 0.0);
  EXPECT_GE(c.node.engagement.switch_margin, 0.0);
  // As long as the re-identification gallery remembers the person: past it the same id
  // cannot come back, so a longer wait would only be blindness.
  EXPECT_DOUBLE_EQ(c.node.engagement.lost_wait, c.tracker.reid.memory);
}

}  // namespace
