// Pinhole intrinsics and the floor plane, as the depth stages use them. Points are in the
// camera optical frame (x right, y down, z forward, metres).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace pdt {

// Intrinsics of the (registered) depth image at full resolution. Defaults: Kinect v1.
struct CameraIntrinsics {
  float fx = 525.0f;  // px
  float fy = 525.0f;  // px
  float cx = 319.5f;  // px
  float cy = 239.5f;  // px

  Eigen::Vector3f backProject(float u, float v, float z) const {
    return {(u - cx) * z / fx, (v - cy) * z / fy, z};
  }
};

// Floor as height(p) = normal . p + offset, with `normal` the unit "up" vector in the camera
// frame; offset is therefore the camera's height above the floor.
struct FloorPlane {
  Eigen::Vector3f normal{0.0f, -1.0f, 0.0f};
  float offset = 0.0f;  // m

  float height(const Eigen::Vector3f& p) const { return normal.dot(p) + offset; }
};

// The floor implied by a camera mounting: T_base_camera maps optical-frame points into a
// frame whose z = 0 plane is the floor and whose z axis points up (base_footprint).
inline FloorPlane floorFromMounting(const Eigen::Isometry3f& T_base_camera) {
  FloorPlane f;
  // height = e_z . (R p + t) = (R^T e_z) . p + t_z
  f.normal = T_base_camera.linear().row(2).transpose().normalized();
  f.offset = T_base_camera.translation().z();
  return f;
}

// Mounting of a camera `height` metres above the floor, looking forward and pitched down by
// `tilt_down` radians (positive = towards the floor), as T_base_camera (base: x forward,
// y left, z up).
inline Eigen::Isometry3f mountingTransform(float height, float tilt_down) {
  Eigen::Matrix3f optical_to_base;  // optical (x right, y down, z fwd) -> base (x fwd, y left, z up)
  optical_to_base << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Eigen::Isometry3f T = Eigen::Isometry3f::Identity();
  T.linear() = Eigen::AngleAxisf(tilt_down, Eigen::Vector3f::UnitY()).toRotationMatrix() *
               optical_to_base;
  T.translation() = Eigen::Vector3f(0.0f, 0.0f, height);
  return T;
}

}  // namespace pdt
