// Classic full-frame baselines the integrated detector is compared with (doc/runner_output.md,
// variants hog_full and haar): OpenCV's default HOG people detector and the Haar upper-body
// cascade, each scanning the whole image with no depth gating. Their pixel boxes become
// PersonDetections through boxToPerson, the same projection for every variant, so the
// evaluation compares detectors and not projections.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/objdetect.hpp>

#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "pdt/core/camera.h"
#include "pdt/core/haar_fallback.h"
#include "pdt/core/person_detector.h"
#include "pdt/core/sensor_model.h"

namespace pdt {

// Which part of a box holds the body's own depth (fractions of the box width / height),
// away from the background that shows beside the shoulders, above the head and between legs.
struct BoxCore {
  float x0 = 0.25f, x1 = 0.75f;  // columns: the middle half
  float y0 = 0.2f, y1 = 0.5f;    // rows: the torso of a full-body box

  static BoxCore fullBody() { return {}; }
  // Head-and-shoulders box: as PersonDetector's Haar layer (rows h/3 to 5h/6).
  static BoxCore upperBody() { return {0.25f, 0.75f, 1.0f / 3.0f, 5.0f / 6.0f}; }
};

struct BoxToPersonParams {
  int min_valid_pixels = 10;       // valid depths needed in the core (default 10)
  float min_width_m = 0.0f;        // metric box width limits, m (default 0 = none)
  float max_width_m = 1e9f;        // m (default: none)
  MeasurementNoise noise;          // R of the ground point (sensor_model.h)
};

// A pixel box to a person on the floor: median valid depth z in the box's `core` (sampled
// every 2nd pixel), the core's centre back-projected at z as the body point (optical frame),
// dropped onto the floor of `T_base_camera` (base_link <- optical; z = 0 is the floor) and
// expressed in base_link, with the sensor model's covariance (z unset, 1e4). nullopt when
// the core has too few valid depths or the metric width is outside the limits.
// `depth`: CV_32FC1 metres, NaN invalid.
std::optional<PersonDetection> boxToPerson(const cv::Rect& box, const BoxCore& core,
                                           const cv::Mat& depth, const CameraIntrinsics& k,
                                           const Eigen::Isometry3f& T_base_camera,
                                           DetectorLayer layer, double confidence,
                                           const BoxToPersonParams& params = {});

// Full-frame HOG as a fair classic baseline: OpenCV's Dalal-Triggs people detector with the
// settings of OpenCV's peopledetect sample (stride 8, padding 32, pyramid step 1.05,
// grouping 2) on the FULL-resolution image,
// because at half resolution a 1.7 m person farther than ~4.6 m is shorter than the 96 px
// body of the 64x128 window and would be missed by construction; image_scale < 1 is there
// for timing experiments only.
struct FullFrameHogParams {
  double image_scale = 1.0;     // the image is resized by this first (default 1 = full)
  double hit_threshold = 0.0;   // SVM margin (default 0, OpenCV's)
  double pyramid_scale = 1.05;  // (default 1.05, OpenCV's)
  int group_threshold = 2;      // rectangle grouping (default 2, OpenCV's)
  // Image padding, px (default 32, as OpenCV's classic peopledetect sample): without it a
  // person whose feet are cut by the image border is missed (five_people.pcd: 1 box at
  // padding 0, 3 of the 5 people at 16 or 32).
  int padding = 32;
  // The 64x128 window has ~16 px margins around the body; boxes are shrunk as OpenCV's
  // peopledetect sample does (x + 10 %, y + 7 %, 80 % of the size) to the body's extent.
  bool tighten = true;
};

struct BaselineHit {
  cv::Rect rect;          // full-image pixels
  double confidence = 0;  // HOG: SVM margin (grouped: the best member's); Haar: neighbours
};

class FullFrameHog {
 public:
  explicit FullFrameHog(const FullFrameHogParams& params = {});
  std::vector<BaselineHit> detect(const cv::Mat& bgr) const;

 private:
  FullFrameHogParams params_;
  cv::HOGDescriptor hog_;
};

// Haar upper-body cascade (HaarCascadeDetector) on the whole frame as one region. The
// cascade's region is downscaled to params.max_region_side first, so callers set that to
// the scan resolution wanted (the runner uses 640: full resolution; at 200, the fallback
// default, shoulders farther than ~3 m are below the 24 px minimum window).
class FullFrameHaar {
 public:
  explicit FullFrameHaar(const HaarParams& params);  // throws if the cascade cannot load
  std::vector<BaselineHit> detect(const cv::Mat& bgr);

 private:
  HaarCascadeDetector cascade_;
};

}  // namespace pdt
