// What the tracker needs to know about the camera: where it sits on the robot, what it can
// see (field of view on the ground plane) and how noisy a person's position measured from
// it is (Kinect v1 depth noise grows with the square of the depth).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "pdt/core/camera.h"

namespace pdt {

// Camera pose on the ground plane of base_link (height and tilt do not matter here).
struct CameraMount2D {
  double x = 0.10;    // m forward of base_link (default: the project's Kinect mount)
  double y = 0.0;     // m to the left
  double yaw = 0.0;   // rad, optical axis heading in base_link (0 = straight ahead)
};

// Region of the ground plane in which a standing person is detectable.
struct FieldOfView {
  CameraMount2D mount;
  double half_angle_deg = 28.5;  // Kinect v1 horizontal half-FOV (57 deg total)
  double min_range = 0.5;        // m from the camera; nearer the depth is invalid
  double max_range = 8.0;        // m from the camera; farther the depth is unusable
  // A person is "in view" only if inside the FOV shrunk by this margin: at the border the
  // body is cut and detections stop before the centre actually leaves.
  double margin_deg = 3.0;       // deg (default 3)
  double margin_range = 0.2;     // m (default 0.2)

  bool contains(const Eigen::Vector2d& p_base, bool with_margin = true) const;
};

// Measurement noise of a detected ground position (per the Kinect v1 model of Khoshelham
// and Elberink: sigma_z(d) = 1.425e-3 d^2 m along the ray), plus a lateral error from the
// pixel quantisation and segmentation, plus the body-centre ambiguity of a deformable body.
struct MeasurementNoise {
  double depth_coeff = 1.425e-3;  // 1/m: sigma_z = depth_coeff * d^2 (default 1.425e-3)
  double lateral_base = 0.03;     // m: sigma_lat = lateral_base + lateral_per_m * d (0.03)
  double lateral_per_m = 0.01;    // m per m of depth (default 0.01)
  // Isotropic term: the ground point under a walking body's centre is not a fixed point of
  // the visible surface (arm swing, gait, surface vs centre offset).
  double body = 0.05;             // m (default 0.05)
};

// The camera's view on the ground from what the detector used for a frame: the mounting
// (base_link <- optical; its position and the optical axis's heading), the intrinsics'
// horizontal half angle at `image_width` and the depth range. Margins keep `margins`' values.
FieldOfView cameraFieldOfView(const Eigen::Isometry3f& T_base_camera, const CameraIntrinsics& k,
                              int image_width, double min_range, double max_range,
                              const FieldOfView& margins);

// R (2x2, m^2) of a detection at p_base (base_link) seen from `mount`.
Eigen::Matrix2d measurementCovariance(const Eigen::Vector2d& p_base, const CameraMount2D& mount,
                                      const MeasurementNoise& noise);

}  // namespace pdt
