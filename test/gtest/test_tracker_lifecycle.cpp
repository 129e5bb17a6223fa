// Track identities and lifecycle: confirmation, crossings, leaving the view, clutter.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "tracker_sim.h"

namespace {

using pdt::AssociationMode;
using pdt_test::Sim;

constexpr double kDt = 1.0 / 30.0;

const char* name(AssociationMode m) { return m == AssociationMode::kPaper ? "paper" : "global"; }

// Positions that exist only in [t_on, t_off] (NaN otherwise: the person is absent).
pdt_test::PositionFn during(pdt_test::PositionFn f, double t_on, double t_off) {
  return [f, t_on, t_off](double t) -> Eigen::Vector2d {
    return t >= t_on && t <= t_off ? f(t) : Eigen::Vector2d(NAN, NAN);
  };
}

// Both people keep one distinct id over every frame in which both are tracked, and each is
// tracked in at least 90 % of the frames.
void expectIdsSurvive(const std::vector<pdt_test::FrameRecord>& recs, const char* what) {
  std::uint32_t id[2] = {0, 0};
  int tracked[2] = {0, 0};
  for (const pdt_test::FrameRecord& r : recs) {
    for (int k = 0; k < 2; ++k) {
      if (r.id_of_person[k] == 0) continue;
      ++tracked[k];
      if (id[k] == 0) id[k] = r.id_of_person[k];
      EXPECT_EQ(r.id_of_person[k], id[k]) << what << ": person " << k << " at t=" << r.time;
    }
  }
  EXPECT_NE(id[0], id[1]) << what;
  for (int k = 0; k < 2; ++k) {
    EXPECT_GT(tracked[k], 0.9 * static_cast<double>(recs.size()) - 10) << what << " person " << k;
  }
}

class Crossing : public ::testing::TestWithParam<std::tuple<AssociationMode, bool>> {
 protected:
  Sim makeSim() const {
    Sim sim;
    sim.params.association.mode = std::get<0>(GetParam());
    const bool colours = std::get<1>(GetParam());
    sim.people.resize(2);
    sim.people[0].width = 0.50;
    sim.people[0].height = 1.75;
    sim.people[1].width = 0.45;
    sim.people[1].height = 1.65;
    if (colours) {
      sim.people[0].histogram = pdt_test::hueHistogram(1);
      sim.people[1].histogram = pdt_test::hueHistogram(5);
    }
    return sim;
  }
};

TEST_P(Crossing, HeadOnPassAt0p6mSeparation) {
  Sim sim = makeSim();
  sim.people[0].position = pdt_test::walking({1.5, 0.3}, {1.0, 0.0});
  sim.people[1].position = pdt_test::walking({5.0, -0.3}, {-1.0, 0.0});
  pdt::Tracker tracker(sim.params);
  expectIdsSurvive(sim.run(tracker, 0.0, 3.5, kDt), name(std::get<0>(GetParam())));
}

TEST_P(Crossing, DiagonalXCrossingWith0p6mClosestApproach) {
  Sim sim = makeSim();
  const double phi = 20.0 * M_PI / 180.0;
  const Eigen::Vector2d c(3.5, 0.0), va(std::cos(phi), std::sin(phi)), vb(std::cos(phi), -std::sin(phi));
  const double delta = 0.6 / std::cos(phi);  // B passes the centre delta s later: 0.6 m apart
  sim.people[0].position = pdt_test::walking(c, va, 2.0);
  sim.people[1].position = pdt_test::walking(c, vb, 2.0 + delta);
  pdt::Tracker tracker(sim.params);
  expectIdsSurvive(sim.run(tracker, 0.0, 3.6, kDt), name(std::get<0>(GetParam())));
}

TEST_P(Crossing, InFrontAtDifferentDepthsImageBoxesOverlap) {
  Sim sim = makeSim();
  // Both reach y = 0 at t = 1.5 s: same bearing, 1.5 m apart in depth.
  sim.people[0].position = during(pdt_test::walking({2.0, -0.8}, {0.0, 1.0}, 0.7), 0.7, 2.3);
  sim.people[1].position = pdt_test::walking({3.5, 1.5}, {0.0, -1.0});
  pdt::Tracker tracker(sim.params);
  std::vector<pdt_test::FrameRecord> recs = sim.run(tracker, 0.0, 3.0, kDt);
  // Only the frames in which both are present count.
  recs.erase(std::remove_if(recs.begin(), recs.end(),
                            [](const pdt_test::FrameRecord& r) { return r.time < 0.9 || r.time > 2.3; }),
             recs.end());
  expectIdsSurvive(recs, name(std::get<0>(GetParam())));
}

INSTANTIATE_TEST_SUITE_P(BothModes, Crossing,
                         ::testing::Combine(::testing::Values(AssociationMode::kPaper,
                                                              AssociationMode::kGlobal),
                                            ::testing::Bool()));

class Lifecycle : public ::testing::TestWithParam<AssociationMode> {};

TEST_P(Lifecycle, StandingAndSittingPeopleConfirmedInFourFrames) {
  Sim sim;
  sim.params.association.mode = GetParam();
  sim.people.push_back(pdt_test::person(pdt_test::standing(2.5, 0.3)));
  sim.people.push_back(pdt_test::person(pdt_test::standing(4.0, -1.0), 0.6, 1.2));  // sitting
  pdt::Tracker tracker(sim.params);
  const std::vector<pdt_test::FrameRecord> recs = sim.run(tracker, 0.0, 1.0, kDt);
  EXPECT_EQ(recs[2].confirmed, 0);
  EXPECT_EQ(recs[3].confirmed, 2);  // fourth frame (confirm_hits = 4)
  EXPECT_EQ(recs.back().confirmed, 2);
  EXPECT_EQ(tracker.tracks().size(), 2u);
}

// Walks left out of the view from (3, 0) at 1 m/s, waits out of view, walks back.
std::uint32_t idAfterLeaving(AssociationMode mode, double wait, std::uint32_t* first) {
  Sim sim;
  sim.params.association.mode = mode;
  sim.people.push_back(pdt_test::person([wait](double t) -> Eigen::Vector2d {
    if (t < 2.5) return {3.0, t};
    if (t < 2.5 + wait) return {3.0, 2.5};
    return {3.0, 2.5 - (t - 2.5 - wait)};
  }));
  pdt::Tracker tracker(sim.params);
  const std::vector<pdt_test::FrameRecord> recs = sim.run(tracker, 0.0, 5.0 + wait, kDt);
  *first = recs[10].id_of_person[0];
  return recs.back().id_of_person[0];
}

TEST_P(Lifecycle, OutOfViewAndBackSameIdWithinReidWindowNewAfter) {
  std::uint32_t first = 0;
  // Unmatched for about 1.8 s + wait: 3.3 s is inside the 5 s window, 5.8 s is not.
  EXPECT_EQ(idAfterLeaving(GetParam(), 1.5, &first), first);
  EXPECT_NE(first, 0u);
  const std::uint32_t later = idAfterLeaving(GetParam(), 4.0, &first);
  EXPECT_NE(later, 0u);
  EXPECT_NE(later, first);
}

TEST_P(Lifecycle, RobotTurnsAwayAndBackSameId) {
  Sim sim;
  sim.params.association.mode = GetParam();
  sim.people.push_back(pdt_test::person(pdt_test::standing(3.0, 0.5)));
  sim.robot = [](double t) {
    const double rate = 45.0 * M_PI / 180.0;
    const double yaw = t < 1.0 ? 0.0 : t < 3.0 ? rate * (t - 1.0) : t < 4.0 ? 2.0 * rate
                     : std::max(0.0, 2.0 * rate - rate * (t - 4.0));
    return pdt::Pose2D{0.0, 0.0, yaw};
  };
  pdt::Tracker tracker(sim.params);
  const std::vector<pdt_test::FrameRecord> recs = sim.run(tracker, 0.0, 7.0, kDt);
  EXPECT_NE(recs[20].id_of_person[0], 0u);
  EXPECT_EQ(recs.back().id_of_person[0], recs[20].id_of_person[0]);
  EXPECT_LT(recs.back().error_of_person[0], 0.1);
}

INSTANTIATE_TEST_SUITE_P(BothModes, Lifecycle,
                         ::testing::Values(AssociationMode::kPaper, AssociationMode::kGlobal),
                         [](const auto& info) { return std::string(name(info.param)); });

}  // namespace
