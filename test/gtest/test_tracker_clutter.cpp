// Isolated false detections (clutter) must not become confirmed tracks, nor disturb a
// real person's track.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "tracker_sim.h"

namespace {

using pdt::AssociationMode;

constexpr double kDt = 1.0 / 30.0;

struct ClutterResult {
  int false_confirmed = 0;     // distinct ids ever confirmed that are not the person's
  std::set<std::uint32_t> person_ids;  // ids of the person's confirmed track over the run
};

// `per_frame` clutter detections per frame, uniform in area over the FOV, for `frames`
// frames; optionally a person standing at (3, 0). Sizes known (random) or unknown (NaN).
ClutterResult runClutter(AssociationMode mode, int per_frame, int frames, bool person,
                         bool sizes) {
  pdt_test::Sim sim;
  sim.params.association.mode = mode;
  if (person) sim.people.push_back(pdt_test::person(pdt_test::standing(3.0, 0.0)));
  const pdt::FieldOfView& fov = sim.params.fov;
  std::mt19937 rng(2024);
  const double half = fov.half_angle_deg * M_PI / 180.0;
  std::uniform_real_distribution<double> angle(-half, half);
  std::uniform_real_distribution<double> r2(fov.min_range * fov.min_range,
                                            fov.max_range * fov.max_range);
  std::uniform_real_distribution<double> width(0.2, 0.8), height(0.5, 2.0);
  pdt::Tracker tracker(sim.params);
  ClutterResult res;
  std::set<std::uint32_t> confirmed;
  for (int k = 0; k < frames; ++k) {
    const double t = k * kDt;
    std::vector<pdt::Detection> dets = sim.detect(t);
    for (int c = 0; c < per_frame; ++c) {
      const double a = angle(rng), r = std::sqrt(r2(rng));
      pdt::Detection d;
      d.position = Eigen::Vector2d(fov.mount.x + r * std::cos(a), fov.mount.y + r * std::sin(a));
      if (sizes) {
        d.width = width(rng);
        d.height = height(rng);
      }
      dets.push_back(d);
    }
    tracker.step(t, pdt::OdometryInput{sim.robot(t), true}, dets);
    const pdt_test::FrameRecord rec = sim.record(tracker, t);
    if (person && k > 5 && rec.id_of_person[0] != 0) res.person_ids.insert(rec.id_of_person[0]);
    for (const pdt::Track& tr : tracker.tracks()) {
      if (tr.isConfirmed()) confirmed.insert(tr.id);
    }
  }
  for (const std::uint32_t id : confirmed) res.false_confirmed += res.person_ids.count(id) ? 0 : 1;
  return res;
}

class Clutter : public ::testing::TestWithParam<AssociationMode> {};

TEST_P(Clutter, TwoPerFrameOverThousandFramesConfirmNothing) {
  const ClutterResult with_sizes = runClutter(GetParam(), 2, 1000, false, true);
  const ClutterResult no_sizes = runClutter(GetParam(), 2, 1000, false, false);
  std::printf("[ clutter ] %s: %d false confirmed tracks with sizes, %d without\n",
              GetParam() == AssociationMode::kPaper ? "paper" : "global",
              with_sizes.false_confirmed, no_sizes.false_confirmed);
  EXPECT_EQ(with_sizes.false_confirmed, 0);
  EXPECT_LE(no_sizes.false_confirmed, 0);
}

TEST_P(Clutter, PersonKeepsOneIdAmongClutter) {
  const ClutterResult res = runClutter(GetParam(), 2, 600, true, true);
  EXPECT_EQ(res.person_ids.size(), 1u);
  EXPECT_EQ(res.false_confirmed, 0);
}

INSTANTIATE_TEST_SUITE_P(BothModes, Clutter,
                         ::testing::Values(AssociationMode::kPaper, AssociationMode::kGlobal),
                         [](const auto& info) {
                           return std::string(info.param == AssociationMode::kPaper ? "paper"
                                                                                    : "global");
                         });

}  // namespace
