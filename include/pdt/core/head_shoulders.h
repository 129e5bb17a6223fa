// Head-and-shoulders profile of a depth blob: the upper-body cue for a person close to the
// robot (0.6-1.6 m) whose lower body is below the image, where the HOG window (a whole body
// standing on the floor) cannot fit. It needs no floor: widths are measured on the blob's
// own points in bands below its top, along the floor normal when a floor is known, else
// along the camera's -y axis (a robot camera's pitch barely changes a local profile).
//
// The limits are human measurements, not fitted to any data set: adult head breadth is
// 0.14-0.17 m (0.2 m with hair; the depth edge adds ~2 px each side), shoulder breadth
// (bideltoid) 0.40-0.50 m, so seen from the front the shoulders are 2-3 heads wide. A head
// seen in profile is ~0.2 m long over a ~0.3 m deep chest: the ratio test fails there, and
// the image classifiers are the ones to catch it.
#pragma once

#include <cmath>
#include <vector>

#include <opencv2/core.hpp>

#include "pdt/core/blob.h"
#include "pdt/core/camera.h"
#include "pdt/core/plane_fit.h"

namespace pdt {

struct HeadShouldersParams {
  bool enabled = true;            // (default true)
  float max_depth = 1.6f;         // m: farther people are HOG's (default 1.6)
  float head_band = 0.20f;        // m below the top: the head (default 0.20)
  float shoulder_begin = 0.28f;   // m below the top: the shoulder band (defaults 0.28-0.45)
  float shoulder_end = 0.45f;
  float min_head_width = 0.10f;   // m (default 0.10)
  float max_head_width = 0.28f;   // m (default 0.28)
  float min_shoulder_width = 0.30f;  // m (default 0.30)
  float max_shoulder_width = 0.80f;  // m (default 0.80: arms beside the body)
  float min_ratio = 1.5f;         // shoulder width / head width (default 1.5)
  float max_head_offset = 0.12f;  // m: head centre to shoulder centre, across (default 0.12)
  // With a floor: the head's top at least this high, m (default 1.0: a seated adult's is
  // 1.1-1.3 m; a chair's backrest or a couch's back is lower).
  float min_top_height = 1.0f;
  int stride = 2;                 // pixels between samples (default 2)
  int min_band_pixels = 20;       // samples per band (default 20)
  // The blob must reach the image's bottom edge (the lower body out of view) and its top
  // must not touch the top edge (the head in view) (default true).
  bool require_cut_bottom = true;
  // A blob whose legs are in view, so that HOG had the whole body to look at, counts by its
  // profile only when HOG's margin for it is above this too: two independent cues (image
  // appearance, depth shape), each short of its own bar, agreeing. Margin 0 is the linear
  // SVM's own decision boundary. NaN = never (default NaN: the profile alone, cut bodies
  // only).
  float min_hog_margin_uncut = std::nanf("");
  // Heads inside a blob that also holds what the person touches (a couch a seated person
  // leans on, a table): the profile is also measured around each peak of the blob's top
  // contour, on the points within peak_window across of it (m; default 0 = off; half the
  // widest shoulders, max_shoulder_width / 2, is the natural value). A peak must rise at
  // least min_head_rise (m, default 0.15: the shoulders are 0.25-0.30 below the top of the
  // head) above the rest of its window outside the head; contour bins are peak_bin wide (m,
  // default 0.04), at most max_peaks peaks per blob (default 3).
  float peak_window = 0.0f;
  float min_head_rise = 0.15f;
  float peak_bin = 0.04f;
  int max_peaks = 3;
};

struct HeadShouldersResult {
  bool person = false;
  float head_width = 0.0f;      // m
  float shoulder_width = 0.0f;  // m
  float ratio = 0.0f;           // shoulder / head width
  float head_offset = 0.0f;     // m
  float top_height = 0.0f;      // m above the floor; NaN without a floor
  cv::Rect head_box;            // full-resolution pixels of the head band
};

// The profile of `blob`, from the pixels of `depth` (CV_32FC1 m, NaN invalid) in its box and
// within its depth range (+-5 cm): the blob message carries no pixel mask, and a close
// person stands well in front of what is behind. person = every limit above holds.
HeadShouldersResult headShoulders(const cv::Mat& depth, const CameraIntrinsics& k,
                                  const FloorEstimate& floor, const Blob& blob,
                                  const HeadShouldersParams& params);

// A person found at a peak of a merged blob's top contour (peak_window above).
struct HeadShouldersPeak {
  HeadShouldersResult profile;
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();  // camera frame, m: the upper body's
  cv::Rect box;                                        // pixels of the upper body
};

// The persons at the peaks of `blob`'s top contour (empty when peak_window is 0).
std::vector<HeadShouldersPeak> headShouldersPeaks(const cv::Mat& depth,
                                                  const CameraIntrinsics& k,
                                                  const FloorEstimate& floor, const Blob& blob,
                                                  const HeadShouldersParams& params);

// The breadth (m) of the head at the top of an upper body in `box` (pixels) at depth `z`:
// down from the first row with a body pixel (within `band` of `z`) in the box's middle fifth
// of columns, over `head_band` metres, the run of body pixels through the head in each row;
// the 90th percentile of the rows' widths (breadth is a head's widest extent, as
// anthropometry measures it). 0 when the middle columns hold no body pixel. With a finite
// `max_step` (m) the run also ends where two neighbouring pixels differ in depth by more:
// a wall a hand's breadth behind the head is within `band` but not part of the head.
float headBreadth(const cv::Mat& depth, const CameraIntrinsics& k, const cv::Rect& box, float z,
                  float band, float head_band, float max_step = HUGE_VALF);

}  // namespace pdt
