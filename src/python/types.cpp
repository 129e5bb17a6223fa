#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "bindings.h"
#include "pdt/core/floor_tracker.h"

namespace py = pybind11;

namespace pdt {
namespace python {

namespace {

Mounting mountingFrom(double height, double pitch_deg, double x, double y, double yaw_deg) {
  Eigen::Isometry3f T = mountingTransform(static_cast<float>(height),
                                          static_cast<float>(pitch_deg * M_PI / 180.0));
  const Eigen::AngleAxisf yaw(static_cast<float>(yaw_deg * M_PI / 180.0),
                              Eigen::Vector3f::UnitZ());
  T.linear() = yaw.toRotationMatrix() * T.linear();
  T.translation() = Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y),
                                    static_cast<float>(height));
  return Mounting{T};
}

Mounting mountingFromMatrix(const Eigen::Matrix4d& m) {
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  const bool rigid = m.allFinite() && (R * R.transpose() - Eigen::Matrix3d::Identity())
                                              .cwiseAbs().maxCoeff() < 1e-3 &&
                     R.determinant() > 0.0 && m.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1));
  if (!rigid) throw py::value_error("matrix: expected a finite 4x4 rigid transform");
  if (!(m(2, 3) > 0.0)) throw py::value_error("matrix: the camera must be above the floor");
  Mounting out;
  out.T.matrix() = m.cast<float>();
  return out;
}

constexpr const char* kLayers[] = {"hog", "haar", "depth", "head_shoulders"};
constexpr const char* kExtents[] = {"full_body", "upper_body", "seated"};

template <size_t N>
int indexOf(const char* const (&names)[N], const std::string& name, const char* what) {
  for (size_t i = 0; i < N; ++i) {
    if (name == names[i]) return static_cast<int>(i);
  }
  std::string all;
  for (size_t i = 0; i < N; ++i) all += std::string(i ? ", " : "") + names[i];
  throw py::value_error(std::string(what) + " '" + name + "' is not one of " + all);
}

void requireFinitePositive(double v, const char* what) {
  if (!(std::isfinite(v) && v > 0.0)) {
    throw py::value_error(std::string(what) + " must be finite and > 0, got " +
                          std::to_string(v));
  }
}

py::object appearanceArray(const PersonDetection& p) {
  if (p.appearance.empty()) return py::none();
  cv::Mat h = p.appearance.isContinuous() ? p.appearance : p.appearance.clone();
  py::array_t<float> a({h.rows, h.cols});
  std::copy(h.ptr<float>(), h.ptr<float>() + h.total(), a.mutable_data());
  return std::move(a);
}

void setAppearance(PersonDetection& p, const py::object& value) {
  if (value.is_none()) {
    p.appearance.release();
    return;
  }
  const auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!a || a.ndim() != 2 || a.shape(0) != 8 || a.shape(1) != 8) {
    throw py::value_error("appearance: expected an 8x8 float32 hue-saturation histogram");
  }
  p.appearance = cv::Mat(8, 8, CV_32F, const_cast<float*>(a.data())).clone();
}

std::string personRepr(const PersonDetection& p) {
  std::ostringstream s;
  s.precision(3);
  s << std::fixed << "Person(layer='" << layerName(p.layer) << "', confidence="
    << p.confidence << ", position_base=(" << p.position_base.x() << ", "
    << p.position_base.y() << "), depth=" << p.position_camera.z() << " m, bbox=("
    << p.bbox.x << ", " << p.bbox.y << ", " << p.bbox.width << ", " << p.bbox.height << "))";
  return s.str();
}

}  // namespace

const char* layerName(DetectorLayer layer) { return kLayers[static_cast<int>(layer) % 4]; }
DetectorLayer layerFromName(const std::string& name) {
  return static_cast<DetectorLayer>(indexOf(kLayers, name, "layer"));
}
const char* extentName(BodyExtent extent) { return kExtents[static_cast<int>(extent) % 3]; }
BodyExtent extentFromName(const std::string& name) {
  return static_cast<BodyExtent>(indexOf(kExtents, name, "extent"));
}

void bindTypes(py::module_& m) {
  py::class_<Camera>(m, "Camera", "Pinhole intrinsics of a width x height (depth-registered) "
                                  "image, pixels.")
      .def(py::init([](float fx, float fy, float cx, float cy, int width, int height) {
             requireFinitePositive(fx, "fx");
             requireFinitePositive(fy, "fy");
             if (!std::isfinite(cx) || !std::isfinite(cy)) {
               throw py::value_error("cx and cy must be finite");
             }
             if (width <= 0 || height <= 0) {
               throw py::value_error("width and height must be > 0, got " +
                                     std::to_string(width) + "x" + std::to_string(height));
             }
             return Camera{CameraIntrinsics{fx, fy, cx, cy}, width, height};
           }),
           py::arg("fx"), py::arg("fy"), py::arg("cx"), py::arg("cy"), py::arg("width"),
           py::arg("height"))
      .def_property_readonly("fx", [](const Camera& c) { return c.k.fx; })
      .def_property_readonly("fy", [](const Camera& c) { return c.k.fy; })
      .def_property_readonly("cx", [](const Camera& c) { return c.k.cx; })
      .def_property_readonly("cy", [](const Camera& c) { return c.k.cy; })
      .def_readonly("width", &Camera::width)
      .def_readonly("height", &Camera::height)
      .def("__repr__", [](const Camera& c) {
        std::ostringstream s;
        s << "Camera(fx=" << c.k.fx << ", fy=" << c.k.fy << ", cx=" << c.k.cx << ", cy="
          << c.k.cy << ", width=" << c.width << ", height=" << c.height << ")";
        return s.str();
      });

  py::class_<Mounting>(m, "Mounting",
                       "The camera on the robot (base_link: x forward, y left, z up): a "
                       "prior that the floor tracker checks against the floor it fits.")
      .def(py::init([](double height, double pitch_deg, double x, double y, double yaw_deg) {
             requireFinitePositive(height, "height");
             if (!std::isfinite(pitch_deg) || std::abs(pitch_deg) >= 90.0 ||
                 !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(yaw_deg)) {
               throw py::value_error("pitch_deg must be in (-90, 90) and x, y, yaw_deg finite");
             }
             return mountingFrom(height, pitch_deg, x, y, yaw_deg);
           }),
           py::arg("height"), py::arg("pitch_deg"), py::arg("x") = 0.0, py::arg("y") = 0.0,
           py::arg("yaw_deg") = 0.0,
           "height m above the floor, pitched down by pitch_deg, at (x, y) in base_link, "
           "heading yaw_deg")
      .def_static("from_matrix", &mountingFromMatrix, py::arg("matrix"),
                  "From a 4x4 base_link <- camera optical frame transform (e.g. tf's)")
      .def_property_readonly("height", [](const Mounting& mt) { return mt.T.translation().z(); },
                             "m above the floor")
      .def_property_readonly("pitch_deg", [](const Mounting& mt) {
        return floorPoseFromPlane(floorFromMounting(mt.T)).pitch * 180.0 / M_PI;
      }, "deg, positive = towards the floor")
      .def("matrix", [](const Mounting& mt) { return Eigen::Matrix4f(mt.T.matrix()); },
           "base_link <- camera optical frame, 4x4")
      .def("__repr__", [](const Mounting& mt) {
        const FloorPose f = floorPoseFromPlane(floorFromMounting(mt.T));
        std::ostringstream s;
        s.precision(3);
        s << "Mounting(height=" << f.height << ", pitch_deg=" << f.pitch * 180.0 / M_PI
          << ", roll_deg=" << f.roll * 180.0 / M_PI << ")";
        return s.str();
      });

  py::class_<FieldOfView>(m, "FieldOfView",
                          "The camera's view on the floor for a frame (what the tracker uses "
                          "to tell 'out of view' from 'missed').")
      .def(py::init<>())
      .def_property_readonly("x", [](const FieldOfView& f) { return f.mount.x; })
      .def_property_readonly("y", [](const FieldOfView& f) { return f.mount.y; })
      .def_property_readonly("yaw", [](const FieldOfView& f) { return f.mount.yaw; })
      .def_readonly("half_angle_deg", &FieldOfView::half_angle_deg)
      .def_readonly("min_range", &FieldOfView::min_range)
      .def_readonly("max_range", &FieldOfView::max_range)
      .def("contains", [](const FieldOfView& f, double x, double y) {
        return f.contains(Eigen::Vector2d(x, y));
      }, py::arg("x"), py::arg("y"), "Whether a base_link floor point is in view (margins in).");

  py::class_<PersonDetection>(m, "Person", "One detected person.")
      .def(py::init([](const Eigen::Vector3f& position_base,
                       const std::optional<Eigen::Matrix3d>& covariance, double width,
                       double height, const std::string& extent, const std::string& layer,
                       double confidence) {
             PersonDetection p;
             if (!position_base.allFinite()) throw py::value_error("position_base not finite");
             p.position_base = position_base;
             if (covariance) p.covariance = *covariance;
             p.size = BodySize{width, height};
             p.extent = extentFromName(extent);
             p.layer = layerFromName(layer);
             p.confidence = confidence;
             return p;
           }),
           py::arg("position_base"), py::arg("covariance") = py::none(),
           py::arg("width") = NAN, py::arg("height") = NAN, py::arg("extent") = "full_body",
           py::arg("layer") = "hog", py::arg("confidence") = 0.0,
           "A person from another detector, for Tracker.step: ground point in base_link (m), "
           "its 3x3 covariance (m^2; None = the sensor model's), body width and height (m).")
      .def_property(
          "layer", [](const PersonDetection& p) { return layerName(p.layer); },
          [](PersonDetection& p, const std::string& s) { p.layer = layerFromName(s); },
          "hog | haar | depth | head_shoulders: the layer that confirmed the person")
      .def_readwrite("confidence", &PersonDetection::confidence,
                     "HOG: SVM margin; Haar: merged neighbours; head-shoulders: width ratio")
      .def_readwrite("position_base", &PersonDetection::position_base,
                     "ground point below the body centre, base_link, m")
      .def_readwrite("position_camera", &PersonDetection::position_camera,
                     "visible surface centroid, camera optical frame, m")
      .def_readwrite("covariance", &PersonDetection::covariance,
                     "3x3 covariance of position_base, m^2 (z unset)")
      .def_property(
          "bbox",
          [](const PersonDetection& p) {
            return py::make_tuple(p.bbox.x, p.bbox.y, p.bbox.width, p.bbox.height);
          },
          [](PersonDetection& p, const std::tuple<int, int, int, int>& b) {
            p.bbox = cv::Rect(std::get<0>(b), std::get<1>(b), std::get<2>(b), std::get<3>(b));
          },
          "(x, y, width, height), full-image pixels")
      .def_property(
          "extent", [](const PersonDetection& p) { return extentName(p.extent); },
          [](PersonDetection& p, const std::string& s) { p.extent = extentFromName(s); },
          "full_body | upper_body | seated: what width and height measure")
      .def_property(
          "width", [](const PersonDetection& p) { return p.size.width; },
          [](PersonDetection& p, double v) { p.size.width = v; }, "metric body width, m")
      .def_property(
          "height", [](const PersonDetection& p) { return p.size.height; },
          [](PersonDetection& p, double v) { p.size.height = v; }, "metric body height, m")
      .def_readonly("blob", &PersonDetection::blob, "index of the accepted blob, -1 for Haar")
      .def_property("appearance", &appearanceArray, &setAppearance,
                    "8x8 float32 torso hue-saturation histogram (L1 = 1), or None")
      .def("__repr__", &personRepr);
}

}  // namespace python
}  // namespace pdt
