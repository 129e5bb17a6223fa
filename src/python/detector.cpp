#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "arrays.h"
#include "bindings.h"
#include "pdt/config/pipeline_config.h"
#include "pdt/core/blob_filter.h"
#include "pdt/core/depth_image.h"
#include "pdt/core/sensor_model.h"

namespace py = pybind11;

namespace pdt {
namespace python {

namespace {

// One blob of the frame and what became of it: why a person was missed is usually visible
// here (rejected by the filter, or accepted with a HOG score under the threshold).
struct BlobInfo {
  Blob blob;
  bool accepted = false;
  std::string rejection = "none";  // BlobRejection as text
  double hog_score = std::nan("");  // accepted blobs only; -inf: no window fitted
  // The profile measured on this blob whatever the layer's gates (bottom cut, depth), with
  // detect(..., explain=True) only: it costs ~10 % of a call.
  std::optional<HeadShouldersResult> head_shoulders;
};

// What one detect() call saw besides the persons (the runner's frames.csv row).
struct FrameResult {
  std::vector<BlobInfo> blobs;
  std::vector<PersonDetection> persons;
  DetectorTimings timings;
  double binding_ms = 0.0;  // the whole call in C++, conversions included
  FloorTrackStatus floor;
  Eigen::Matrix4f T_base_camera = Eigen::Matrix4f::Identity();
  FieldOfView field_of_view;
  int n_blobs = 0;
  int n_accepted = 0;
  bool haar_requested = false;
  uint64_t frame = 0;
  double stamp = 0.0;
};

// The runner's integrated pipeline for one frame (src/tools/pipeline.cpp): depth to metres
// with depth_metric.yaml's range, the camera.yaml fallback intrinsics when no camera is
// given, camera.yaml's mounting as the prior unless mounting_source is none.
class Detector {
 public:
  Detector(const PipelineConfig& config, bool haar_async) : config_(config) {
    config_.detector.haar.asynchronous = haar_async;
    detector_ = std::make_unique<PersonDetector>(config_.detector);
    if (config_.camera.mounting_source != "none") configured_ = config_.camera.mounting();
  }

  FrameResult detect(const py::array& bgr, const py::array& depth,
                     const std::optional<Camera>& camera, const py::object& mounting,
                     const std::optional<double>& stamp, bool explain) {
    const auto t0 = std::chrono::steady_clock::now();
    DepthEncoding encoding{};
    const cv::Mat bgr_view = bgrView(bgr);
    const cv::Mat depth_view = depthView(depth, encoding);
    if (bgr_view.size() != depth_view.size()) {
      throw py::value_error("bgr is " + sizeText(bgr_view) + " but depth is " +
                            sizeText(depth_view) + ": they must be registered, same size");
    }
    const CameraIntrinsics k = intrinsics(camera, depth_view);
    const std::optional<Eigen::Isometry3f> prior = mountingPrior(mounting);
    // A Mounting is the robot's own (tf); "config" is camera.yaml's guess (FloorTracker).
    const PriorKind kind =
        py::isinstance<Mounting>(mounting) ? PriorKind::kMeasured : PriorKind::kConfigured;
    FrameResult out;
    {
      py::gil_scoped_release unlocked;  // other Python threads run while we detect
      std::lock_guard<std::mutex> lock(mutex_);
      const double t = stamp ? *stamp : (has_stamp_ ? last_stamp_ + 1.0 / 30.0 : 0.0);
      if (has_stamp_ && !(t > last_stamp_)) {
        throw std::invalid_argument("stamp " + std::to_string(t) +
                                    " s is not after the previous frame's " +
                                    std::to_string(last_stamp_) + " s");
      }
      toMetricDepth(depth_view, encoding, config_.depth_range, depth_m_);
      PersonDetectionResult r = detector_->detect(bgr_view, depth_m_, k, prior, frame_, t, kind);
      has_stamp_ = true;
      last_stamp_ = t;
      out.persons = std::move(r.persons);
      out.timings = r.timings;
      out.floor = r.floor_status;
      out.T_base_camera = r.T_base_camera.matrix();
      out.field_of_view = cameraFieldOfView(r.T_base_camera, k, depth_view.cols,
                                            config_.depth_range.min_depth,
                                            config_.depth_range.max_depth, FieldOfView{});
      out.n_blobs = static_cast<int>(r.blobs.accepted.size() + r.blobs.rejected.size());
      out.n_accepted = static_cast<int>(r.blobs.accepted.size());
      out.blobs = blobInfos(r);
      if (explain) measureProfiles(r.floor, depth_m_, k, out.blobs);
      out.haar_requested = r.haar_requested;
      out.frame = frame_++;
      out.stamp = t;
    }
    out.binding_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return out;
  }

  // The same frame `repeats` times through PersonDetector::detect from C++ (the arrays
  // converted once): the peer of detect() in the binding-overhead benchmark. Returns the
  // mean ms per call. Advances the frame counter and stamp like detect().
  double detectLoopMs(const py::array& bgr, const py::array& depth, const Camera& camera,
                      int repeats) {
    DepthEncoding encoding{};
    const cv::Mat bgr_view = bgrView(bgr);
    const cv::Mat depth_view = depthView(depth, encoding);
    const CameraIntrinsics k = intrinsics(camera, depth_view);
    py::gil_scoped_release unlocked;
    std::lock_guard<std::mutex> lock(mutex_);
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < repeats; ++i) {
      last_stamp_ = has_stamp_ ? last_stamp_ + 1.0 / 30.0 : 0.0;
      has_stamp_ = true;
      toMetricDepth(depth_view, encoding, config_.depth_range, depth_m_);
      detector_->detect(bgr_view, depth_m_, k, configured_, frame_++, last_stamp_);
    }
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return repeats > 0 ? ms / repeats : 0.0;
  }

  const PipelineConfig& config() const { return config_; }

 private:
  static std::string sizeText(const cv::Mat& m) {
    return std::to_string(m.cols) + "x" + std::to_string(m.rows);
  }

  CameraIntrinsics intrinsics(const std::optional<Camera>& camera, const cv::Mat& depth) const {
    if (!camera) {
      return config_.camera.fallbackFor(static_cast<uint32_t>(depth.cols),
                                        static_cast<uint32_t>(depth.rows));
    }
    if (camera->width != depth.cols || camera->height != depth.rows) {
      throw py::value_error("camera is " + std::to_string(camera->width) + "x" +
                            std::to_string(camera->height) + " but the images are " +
                            sizeText(depth));
    }
    return camera->k;
  }

  std::optional<Eigen::Isometry3f> mountingPrior(const py::object& mounting) const {
    if (mounting.is_none()) return std::nullopt;
    if (py::isinstance<py::str>(mounting) && mounting.cast<std::string>() == "config") {
      return configured_;
    }
    if (py::isinstance<Mounting>(mounting)) return mounting.cast<Mounting>().T;
    throw py::value_error("mounting: expected a pdt.Mounting, None (no prior: the floor from "
                          "the depth image alone) or 'config' (camera.yaml's mounting)");
  }

  static std::vector<BlobInfo> blobInfos(const PersonDetectionResult& r) {
    std::vector<BlobInfo> out;
    out.reserve(r.blobs.accepted.size() + r.blobs.rejected.size());
    for (size_t i = 0; i < r.blobs.accepted.size(); ++i) {
      BlobInfo b{r.blobs.accepted[i], true, "none", std::nan(""), std::nullopt};
      if (i < r.hog.size()) b.hog_score = r.hog[i].score;
      out.push_back(b);
    }
    for (const RejectedBlob& rej : r.blobs.rejected) {
      out.push_back(BlobInfo{rej.blob, false, toString(rej.reason), std::nan(""), std::nullopt});
    }
    return out;
  }

  void measureProfiles(const FloorEstimate& floor, const cv::Mat& depth,
                       const CameraIntrinsics& k, std::vector<BlobInfo>& blobs) const {
    HeadShouldersParams measure = config_.detector.head_shoulders;
    measure.require_cut_bottom = false;
    measure.max_depth = std::numeric_limits<float>::infinity();
    for (BlobInfo& b : blobs) b.head_shoulders = headShoulders(depth, k, floor, b.blob, measure);
  }

  PipelineConfig config_;
  std::unique_ptr<PersonDetector> detector_;
  std::optional<Eigen::Isometry3f> configured_;
  std::mutex mutex_;
  cv::Mat depth_m_;
  uint64_t frame_ = 0;
  bool has_stamp_ = false;
  double last_stamp_ = 0.0;
};

py::dict timingsDict(const FrameResult& r) {
  py::dict d;
  d["segmentation"] = r.timings.segmentation;
  d["filter"] = r.timings.filter;
  d["hog"] = r.timings.hog;
  d["haar"] = r.timings.haar;
  d["detector"] = r.timings.total;
  d["call"] = r.binding_ms;
  return d;
}

py::dict floorDict(const FrameResult& r) {
  py::dict d;
  d["source"] = floorSourceName(r.floor.source);
  d["camera_height"] = r.floor.pose.height;
  d["pitch_deg"] = r.floor.pose.pitch * 180.0 / M_PI;
  d["roll_deg"] = r.floor.pose.roll * 180.0 / M_PI;
  d["sigma"] = py::make_tuple(r.floor.sigma.x(), r.floor.sigma.y() * 180.0 / M_PI,
                              r.floor.sigma.z() * 180.0 / M_PI);
  d["prior_disagrees"] = r.floor.prior_disagrees;
  return d;
}

}  // namespace

void bindDetector(py::module_& m) {
  py::class_<BlobInfo>(m, "Blob")
      .def_property_readonly("bbox", [](const BlobInfo& b) {
        return py::make_tuple(b.blob.bbox.x, b.blob.bbox.y, b.blob.bbox.width,
                              b.blob.bbox.height);
      })
      .def_property_readonly("centroid", [](const BlobInfo& b) {
        return Eigen::Vector3d(b.blob.centroid.cast<double>());
      })
      .def_property_readonly("width", [](const BlobInfo& b) { return b.blob.width; })
      .def_property_readonly("height", [](const BlobInfo& b) { return b.blob.height; })
      .def_property_readonly("top_height", [](const BlobInfo& b) { return b.blob.top_height; })
      .def_property_readonly("bottom_height",
                             [](const BlobInfo& b) { return b.blob.bottom_height; })
      .def_property_readonly("area", [](const BlobInfo& b) { return b.blob.area; })
      .def_property_readonly("point_count", [](const BlobInfo& b) { return b.blob.point_count; })
      .def_readonly("accepted", &BlobInfo::accepted)
      .def_readonly("rejection", &BlobInfo::rejection)
      .def_readonly("hog_score", &BlobInfo::hog_score)
      .def_property_readonly("head_shoulders", [](const BlobInfo& b) -> py::object {
        if (!b.head_shoulders) return py::none();
        const HeadShouldersResult& h = *b.head_shoulders;
        py::dict d;
        d["person"] = h.person;
        d["head_width"] = h.head_width;
        d["shoulder_width"] = h.shoulder_width;
        d["ratio"] = h.ratio;
        d["head_offset"] = h.head_offset;
        d["top_height"] = h.top_height;
        return std::move(d);
      })
      .def("__repr__", [](const BlobInfo& b) {
        std::ostringstream o;
        o << "Blob(bbox=(" << b.blob.bbox.x << ", " << b.blob.bbox.y << ", " << b.blob.bbox.width
          << ", " << b.blob.bbox.height << "), z=" << b.blob.centroid.z() << ", w=" << b.blob.width
          << ", h=" << b.blob.height << ", top=" << b.blob.top_height << ", "
          << (b.accepted ? "accepted, hog " + std::to_string(b.hog_score)
                         : "rejected: " + b.rejection)
          << ")";
        return o.str();
      });

  py::class_<FrameResult>(m, "FrameResult")
      .def_readonly("persons", &FrameResult::persons)
      .def_readonly("blobs", &FrameResult::blobs)
      .def_property_readonly("timings", &timingsDict)
      .def_property_readonly("floor", &floorDict)
      .def_readonly("T_base_camera", &FrameResult::T_base_camera)
      .def_readonly("field_of_view", &FrameResult::field_of_view)
      .def_readonly("n_blobs", &FrameResult::n_blobs)
      .def_readonly("n_accepted", &FrameResult::n_accepted)
      .def_readonly("haar_requested", &FrameResult::haar_requested)
      .def_readonly("frame", &FrameResult::frame)
      .def_readonly("stamp", &FrameResult::stamp);

  py::class_<Detector>(m, "_PersonDetector")
      .def(py::init([](const std::string& config_dir, bool haar_async) {
             return std::make_unique<Detector>(loadPipelineConfig(config_dir), haar_async);
           }),
           py::arg("config_dir"), py::arg("haar_async") = false)
      .def("detect", &Detector::detect, py::arg("bgr"), py::arg("depth"),
           py::arg("camera") = py::none(), py::arg("mounting") = "config",
           py::arg("stamp") = py::none(), py::arg("explain") = false)
      .def("_detect_loop_ms", &Detector::detectLoopMs, py::arg("bgr"), py::arg("depth"),
           py::arg("camera"), py::arg("repeats"))
      .def_property_readonly("config_dir",
                             [](const Detector& d) { return d.config().config_dir; });
}

}  // namespace python
}  // namespace pdt
