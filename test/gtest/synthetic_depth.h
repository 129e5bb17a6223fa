// Ray-cast synthetic depth scenes for the segmentation tests and benchmark: a floor, walls,
// boxes and person-like bodies (elliptic-cylinder torso + legs, cylinder head) in a base
// frame (x forward, y left, z up, floor at z = 0) seen by a pinhole camera on a mounting.
// OpenCV + Eigen only, so the benchmark (pdt_core only) can use it too.
#pragma once

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "pdt/core/camera.h"

namespace pdt_test {

struct Box {  // axis-aligned in the base frame
  Eigen::Vector3f lo, hi;
};

struct Cylinder {  // vertical elliptic cylinder
  float x, y, rx, ry, z0, z1;
};

struct Scene {
  bool floor = true;
  std::vector<Box> boxes;
  std::vector<Cylinder> cylinders;

  // A person standing at (x, y): body of depth 2*rx and width 2*ry up to the shoulders,
  // a 0.2 m wide head above. Top at `height`.
  void addPerson(float x, float y, float height, float rx = 0.13f, float ry = 0.23f,
                 float base = 0.0f) {
    cylinders.push_back({x, y, rx, ry, base, base + height - 0.26f});
    cylinders.push_back({x, y, 0.1f, 0.1f, base + height - 0.27f, base + height});
  }
  // A wall facing the camera: the plane x = x0, from y0 to y1, floor to 2.6 m.
  void addWall(float x0, float y0 = -6.0f, float y1 = 6.0f, float thickness = 0.1f) {
    boxes.push_back({{x0, y0, 0.0f}, {x0 + thickness, y1, 2.6f}});
  }
};

inline float rayBox(const Eigen::Vector3f& o, const Eigen::Vector3f& d, const Box& b) {
  float t0 = 0.0f, t1 = std::numeric_limits<float>::max();
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-9f) {
      if (o[i] < b.lo[i] || o[i] > b.hi[i]) return -1.0f;
      continue;
    }
    float a = (b.lo[i] - o[i]) / d[i], c = (b.hi[i] - o[i]) / d[i];
    if (a > c) std::swap(a, c);
    t0 = std::max(t0, a);
    t1 = std::min(t1, c);
    if (t0 > t1) return -1.0f;
  }
  return t0 > 0.0f ? t0 : -1.0f;
}

inline float rayCylinder(const Eigen::Vector3f& o, const Eigen::Vector3f& d, const Cylinder& c) {
  const float ox = (o.x() - c.x) / c.rx, oy = (o.y() - c.y) / c.ry;
  const float dx = d.x() / c.rx, dy = d.y() / c.ry;
  const float A = dx * dx + dy * dy, B = 2.0f * (ox * dx + oy * dy), C = ox * ox + oy * oy - 1.0f;
  const float disc = B * B - 4.0f * A * C;
  if (A < 1e-12f || disc < 0.0f) return -1.0f;
  const float t = (-B - std::sqrt(disc)) / (2.0f * A);
  const float z = o.z() + t * d.z();
  return t > 0.0f && z >= c.z0 && z <= c.z1 ? t : -1.0f;
}

// Depth image (CV_32FC1 m, NaN where nothing is hit or beyond max_depth).
inline cv::Mat renderDepth(const Scene& scene, const pdt::CameraIntrinsics& K,
                           const Eigen::Isometry3f& T_base_camera, cv::Size size = {640, 480},
                           float max_depth = 8.0f) {
  cv::Mat depth(size, CV_32FC1, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  const Eigen::Vector3f o = T_base_camera.translation();
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      // Unnormalised ray with optical z = 1, so the hit parameter t is the depth itself.
      const Eigen::Vector3f d = T_base_camera.linear() *
                                Eigen::Vector3f((u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0f);
      float best = max_depth;
      if (scene.floor && d.z() < -1e-6f) best = std::min(best, -o.z() / d.z());
      for (const Box& b : scene.boxes) {
        const float t = rayBox(o, d, b);
        if (t > 0.0f) best = std::min(best, t);
      }
      for (const Cylinder& c : scene.cylinders) {
        const float t = rayCylinder(o, d, c);
        if (t > 0.0f) best = std::min(best, t);
      }
      if (best < max_depth) depth.at<float>(v, u) = best;
    }
  }
  return depth;
}

}  // namespace pdt_test
