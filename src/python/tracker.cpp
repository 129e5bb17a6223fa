#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "bindings.h"
#include "pdt/config/pipeline_config.h"
#include "pdt/core/engaged_track.h"
#include "pdt/core/tracker.h"
#include "pdt/core/tracker_input.h"

namespace py = pybind11;

namespace pdt {
namespace python {

namespace {

const char* stateName(TrackState s) {
  switch (s) {
    case TrackState::kConfirmed: return "confirmed";
    case TrackState::kCoasting: return "coasting";
    default: return "tentative";
  }
}

// A copy of one track after a step (the tracker's own Track keeps moving).
struct TrackView {
  uint32_t id = 0;
  std::string state;
  Eigen::Vector2d position, velocity;
  Eigen::Matrix4d covariance;
  double age = 0.0;
  int hits = 0, misses = 0;
  bool matched = false, in_view = false, reported = false;
};

TrackView view(const Track& t, double now) {
  return TrackView{t.id, stateName(t.state), t.kf.x.head<2>(), t.kf.x.tail<2>(), t.kf.P,
                   t.age(now), t.hits, t.misses, t.matched, t.in_view, t.reported};
}

class PyTracker {
 public:
  PyTracker(const TrackerParams& params, const EngagementParams& engagement)
      : tracker_(params), engagement_params_(engagement) {}

  std::vector<TrackView> step(double stamp,
                              const std::optional<std::tuple<double, double, double>>& odom,
                              const std::vector<PersonDetection>& persons,
                              const std::optional<FieldOfView>& fov) {
    if (!std::isfinite(stamp)) throw py::value_error("stamp must be finite");
    OdometryInput o;
    if (odom) {
      const auto [x, y, yaw] = *odom;
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(yaw)) {
        throw py::value_error("odometry (x, y, yaw) must be finite; pass None when unknown");
      }
      o.pose = Pose2D{x, y, yaw};
      o.valid = true;
    }
    std::vector<Detection> dets;
    dets.reserve(persons.size());
    for (const PersonDetection& p : persons) dets.push_back(trackerInput(p));
    std::vector<TrackView> out;
    py::gil_scoped_release unlocked;
    std::lock_guard<std::mutex> lock(mutex_);
    if (tracker_.hasTime() && !(stamp > tracker_.lastTime())) {
      throw std::invalid_argument("stamp " + std::to_string(stamp) +
                                  " s is not after the previous step's " +
                                  std::to_string(tracker_.lastTime()) +
                                  " s; the tracks are unchanged (reset() to start over)");
    }
    if (fov) tracker_.setFieldOfView(*fov);
    tracker_.step(stamp, o, dets);
    engaged_ = updateEngagement(tracker_.tracks(), engaged_, stamp, engagement_params_);
    for (const Track& t : tracker_.tracks()) out.push_back(view(t, stamp));
    return out;
  }

  void reset() {
    std::lock_guard<std::mutex> lock(mutex_);
    tracker_.reset();
    engaged_ = {};
  }

  uint32_t engaged() const { return engaged_.id; }
  int rejected() const { return tracker_.status().detections_rejected; }

 private:
  Tracker tracker_;
  EngagementParams engagement_params_;
  Engagement engaged_;
  std::mutex mutex_;
};

std::string trackRepr(const TrackView& t) {
  std::ostringstream s;
  s.precision(3);
  s << std::fixed << "Track(id=" << t.id << ", state='" << t.state << "', position=("
    << t.position.x() << ", " << t.position.y() << "), velocity=(" << t.velocity.x() << ", "
    << t.velocity.y() << "), hits=" << t.hits << ")";
  return s.str();
}

}  // namespace

void bindTracker(py::module_& m) {
  py::class_<TrackView>(m, "Track", "One person's track after a step, base_link.")
      .def_readonly("id", &TrackView::id, "never reused within a Tracker")
      .def_readonly("state", &TrackView::state, "tentative | confirmed | coasting")
      .def_readonly("position", &TrackView::position, "(x, y), m")
      .def_readonly("velocity", &TrackView::velocity, "(vx, vy), m/s")
      .def_readonly("covariance", &TrackView::covariance, "4x4 of (x, y, vx, vy)")
      .def_readonly("age", &TrackView::age, "s since the first detection")
      .def_readonly("hits", &TrackView::hits, "frames with a matched detection")
      .def_readonly("misses", &TrackView::misses, "consecutive frames without one")
      .def_readonly("matched", &TrackView::matched, "updated in this step")
      .def_readonly("in_view", &TrackView::in_view, "predicted inside the camera's view")
      .def_readonly("reported", &TrackView::reported,
                    "a person now: confirmed, matched within report_coast_time")
      .def("__repr__", &trackRepr);

  py::class_<PyTracker>(m, "_Tracker")
      .def(py::init([](const std::string& config_dir) {
             const PipelineConfig config = loadPipelineConfig(config_dir);
             return std::make_unique<PyTracker>(config.tracker, config.node.engagement);
           }),
           py::arg("config_dir"))
      .def("step", &PyTracker::step, py::arg("stamp"), py::arg("odom"), py::arg("persons"),
           py::arg("field_of_view") = py::none())
      .def("reset", &PyTracker::reset)
      .def_property_readonly("engaged_id", &PyTracker::engaged)
      .def_property_readonly("rejected", &PyTracker::rejected);
}

}  // namespace python
}  // namespace pdt
