// The pieces of the pdt._core extension module (module.cpp calls them in this order), and
// the small value types they share.
#pragma once

#include <pybind11/pybind11.h>

#include <Eigen/Geometry>
#include <string>

#include "pdt/core/camera.h"
#include "pdt/core/person_detector.h"

namespace pdt {
namespace python {

// pdt.Camera: pinhole intrinsics of a width x height image.
struct Camera {
  CameraIntrinsics k;
  int width = 640;
  int height = 480;
};

// pdt.Mounting: where the camera sits on the robot (base_link <- optical), as a prior for
// the floor tracker.
struct Mounting {
  Eigen::Isometry3f T = Eigen::Isometry3f::Identity();
};

const char* layerName(DetectorLayer layer);
DetectorLayer layerFromName(const std::string& name);
const char* extentName(BodyExtent extent);
BodyExtent extentFromName(const std::string& name);

void bindTypes(pybind11::module_& m);     // Camera, Mounting, FieldOfView, Person
void bindDetector(pybind11::module_& m);  // _PersonDetector, FrameResult
void bindTracker(pybind11::module_& m);   // Track, _Tracker

}  // namespace python
}  // namespace pdt
