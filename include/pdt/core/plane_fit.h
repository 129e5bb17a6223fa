// Planes in the depth image's point cloud: a constrained RANSAC fit, the floor estimate and
// the large vertical planes (walls) that the robust segmentation cuts away.
#pragma once

#include <opencv2/core.hpp>

#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "pdt/core/camera.h"
#include "pdt/core/mask_components.h"

namespace pdt {

// Kinect v1 axial depth noise (Khoshelham & Elberink 2012): sigma_z(d) = 1.425e-3 d^2.
inline float depthSigma(float z) { return 1.425e-3f * z * z; }

struct PlaneRansacParams {
  int iterations = 60;         // hypotheses per fit (default 60)
  float inlier_base = 0.03f;   // m: a point is an inlier within base + sigmas * sigma_z(d)
  float inlier_sigmas = 2.0f;  // (default 2)
  int score_subset = 400;      // points scored per hypothesis; the winner is rescored on all
  // Hypothesis score = inliers - below_weight * points beyond the inlier band on the far
  // side of the plane from the camera (default 0: side does not matter).
  float below_weight = 0.0f;
};

struct PlaneFit {
  FloorPlane plane;  // signed distance = normal . p + offset; offset >= 0 (camera side +)
  int inliers = 0;
  int beyond = 0;    // points beyond the inlier band, on the far side from the camera
};

// A hypothesis' support: points inside the inlier band (planeInlier) and points beyond it on
// the far side from the camera; RANSAC ranks hypotheses by value().
struct PlaneScore {
  int inliers = 0;
  int beyond = 0;
  float value(const PlaneRansacParams& rp) const { return inliers - rp.below_weight * beyond; }
};

PlaneScore scorePlane(const std::vector<Eigen::Vector3f>& pts, const FloorPlane& plane,
                      const PlaneRansacParams& rp);

// scorePlane(pts, plane, rp).value(rp) > to_beat, usually without scoring every point; when
// true, *value is that value.
bool scoreExceeds(const std::vector<Eigen::Vector3f>& pts, const FloorPlane& plane,
                  const PlaneRansacParams& rp, float to_beat, float* value);

// Rejects a hypothesis before it is scored (orientation / offset constraints).
using PlaneAccept = std::function<bool(const FloorPlane&)>;

inline bool planeInlier(const FloorPlane& plane, const Eigen::Vector3f& p,
                        const PlaneRansacParams& rp) {
  return std::abs(plane.height(p)) < rp.inlier_base + rp.inlier_sigmas * depthSigma(p.z());
}

// RANSAC over `pts`, least-squares refit on the inliers. Deterministic for a given seed.
std::optional<PlaneFit> fitPlaneRansac(const std::vector<Eigen::Vector3f>& pts,
                                       const PlaneRansacParams& params, const PlaneAccept& accept,
                                       uint32_t seed);

// kMounting: the prior (tf / configured mounting), no floor seen; kEstimated: from the depth
// image (no prior, or the prior disagreed); kMountingRefined: fitted and consistent with the
// prior.
enum class FloorSource { kNone, kMounting, kEstimated, kMountingRefined };

struct FloorEstimate {
  FloorSource source = FloorSource::kNone;
  FloorPlane plane;  // valid unless source == kNone
  int inliers = 0;   // RANSAC support at the sampling grid (0 when taken from the mounting)
  bool valid() const { return source != FloorSource::kNone; }
};

struct FloorParams {
  bool estimate = true;              // fit the floor in every frame (FloorTracker fuses it)
  float lower_fraction = 0.6f;       // only the lowest fraction of rows are floor candidates
  float max_candidate_depth = 6.0f;  // m; farther floor points are too noisy to help
  float max_tilt_deg = 40.0f;        // max angle of the floor normal to camera -y
  float min_camera_height = 0.2f;    // m; plausible camera heights
  float max_camera_height = 2.5f;    // m
  int min_inliers = 120;             // RANSAC support needed to trust an estimate
  int grid_step = 4;                 // working-resolution pixels between candidate samples
  // Nothing solid lies below a floor: a plane with more points beneath it than this fraction
  // of its inliers is a table top, a seat or a slanted fit across objects (default 0.1).
  float max_below_fraction = 0.1f;
  // Many hypotheses (default 300): the floor can be a small share of the lower image, and
  // implausible ones are dropped before they are scored.
  PlaneRansacParams ransac{300, 0.03f, 2.0f, 400, 2.0f};
};

// The floor from the depth image alone: among the lower rows, the plane whose normal is within
// max_tilt_deg of camera -y, lying min/max_camera_height below the camera, with the most
// inliers and the fewest points below it (a table top or couch seat can hold more points
// than the floor it stands on, but has the floor beneath it).
// `points`: CV_32FC3 optical-frame points (NaN = invalid) at the working resolution.
std::optional<PlaneFit> fitFloor(const cv::Mat& points, const FloorParams& params);

struct WallParams {
  bool enabled = true;
  int max_walls = 4;                  // planes tried per frame (default 4)
  float max_normal_tilt_deg = 15.0f;  // a wall's normal is within this of horizontal
  // A connected inlier region is wall if it is larger than a group of people could be:
  float min_area = 1.5f;              // m^2 of plane surface (default 1.5), or
  float min_width = 2.0f;             // m of horizontal extent (default 2.0), or
  float min_height = 2.2f;            // m of vertical extent (default 2.2: taller than people)
  int min_inliers = 150;              // RANSAC support at the sampling grid (default 150)
  int grid_step = 4;                  // working-resolution pixels between candidate samples
  PlaneRansacParams ransac{60, 0.03f, 2.0f, 400};
};

// Sets `wall_mask` (CV_8UC1, 255 = wall) over the working image for the pixels of large
// vertical planes among the `candidates` (CV_8UC1 != 0). `up` is the floor normal (or the
// camera's -y). `pixel_area` = downsample^2 / (fx fy): a pixel's area at depth z is
// pixel_area * z^2 / cos(incidence). Returns the number of wall pixels.
int findWalls(const cv::Mat& points, const cv::Mat& candidates, const Eigen::Vector3f& up,
              float pixel_area, const WallParams& params, cv::Mat& wall_mask);

// findWalls' per-frame images, kept by a caller that runs it every frame (see
// SegmentationScratch).
struct WallScratch {
  std::vector<cv::Mat> inliers;  // one inlier mask per plane
  cv::Mat components;            // connected-component labels
  MaskComponentsScratch component_runs;
  cv::Mat piece;                 // one wall piece's mask
};

// As above, with `scratch` reused between calls; the result is the same.
int findWalls(const cv::Mat& points, const cv::Mat& candidates, const Eigen::Vector3f& up,
              float pixel_area, const WallParams& params, cv::Mat& wall_mask,
              WallScratch& scratch);

}  // namespace pdt
