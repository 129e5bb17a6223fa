// The integrated person detector (paper section 3.2, Fig. 2): depth segmentation -> 3D blob
// filter -> HOG on the surviving blobs -> Haar upper-body fallback only when HOG found
// nobody. Each layer shrinks the image area the next, costlier one looks at.
#pragma once

#include <opencv2/core.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pdt/core/blob_filter.h"
#include "pdt/core/body_extent.h"
#include "pdt/core/camera.h"
#include "pdt/core/haar_fallback.h"
#include "pdt/core/head_shoulders.h"
#include "pdt/core/hog_classifier.h"
#include "pdt/core/hog_reuse.h"
#include "pdt/core/segmentation.h"
#include "pdt/core/sensor_model.h"

namespace pdt {

// Which layer confirmed a detection; values are msg/DetectedPerson.msg's DETECTOR_*.
enum class DetectorLayer : uint8_t { kHog = 0, kHaar = 1, kDepth = 2, kHeadShoulders = 3 };

// Which frames the Haar fallback runs in (PersonDetectorParams::haar_gate).
enum class HaarGate { kFrame, kBlob };

struct PersonDetectorParams {
  SegmentationParams segmentation;
  BlobFilterParams filter;
  HogParams hog;
  // HOG results kept for windows whose picture has not changed (default off).
  HogReuseParams hog_reuse;
  HaarParams haar;
  bool use_haar = true;            // the fallback layer (default on)
  // Depth head-and-shoulders profile for close people whose legs are out of view
  // (head_shoulders.h); it looks at every blob HOG did not confirm.
  HeadShouldersParams head_shoulders;
  // Report accepted blobs that no classifier confirmed as DETECTOR_DEPTH (default off: the
  // paper's detector only reports classifier-confirmed people).
  bool emit_depth_only = false;
  // Person height assumed when the blob's top is cut by the image border or unknown.
  float default_person_height = 1.7f;  // m (default 1.7)
  float max_person_height = 2.1f;      // m; clamps the blob's top height (default 2.1)
  // A blob whose top is in [head_dropout_min_top, head_dropout_height) is also tried with its
  // head at max(top, default_person_height): dark hair often gives no depth, and a standing
  // adult's shoulders are 1.3-1.6 m high (defaults 1.25 and 1.55 m).
  float head_dropout_height = 1.55f;
  float head_dropout_min_top = 1.25f;
  // ... and that window must beat the HOG threshold by this margin (default 0.5).
  float head_dropout_margin = 0.5f;
  // On a floor the depth confirmed (not the mounting prior alone), a HOG hit on a blob whose
  // top is in view is a person only if that top, the head, is at least this high, m
  // (default 0 = no limit). A seated adult's head is 1.1-1.3 m above the floor; the backs of
  // chairs that fool HOG are lower.
  float min_head_top = 0.0f;
  // When the floor is the mounting prior alone (no fit has seen it: a shiny floor, a camera
  // looking over it), its ground row can be far off. A blob HOG turned down is then also
  // tried with the floor-free window (its top plus default_person_height, as without any
  // mounting), which must beat the threshold by this margin (default 0.5).
  bool unverified_floor_retry = true;
  float unverified_floor_margin = 0.5f;
  // When the Haar fallback runs. kFrame, the paper's reading ("only when HOG finds
  // nothing"): only in frames where HOG found nobody. kBlob: in every frame, on the regions
  // below, so that a second person HOG misses is looked at while HOG finds a first one.
  HaarGate haar_gate = HaarGate::kFrame;
  // Haar regions: rejected blobs that may hide a person (merged with a wall or furniture:
  // too wide / too tall / top too high / too flat) and accepted blobs HOG turned down.
  float haar_region_pad = 0.2f;       // fraction of the bbox added on each side (0.2)
  float haar_max_depth = 4.5f;        // m; farther the upper body is under ~60 px (4.5)
  int haar_max_regions = 4;           // nearest regions first (default 4)
  float haar_min_width_m = 0.25f;     // metric width limits of a Haar upper body (0.25)
  float haar_max_width_m = 1.1f;      // m (default 1.1)
  // A body whose top is lower than this above the floor is seated (a standing adult's head
  // is 1.5-1.9 m high, a seated one's 1.0-1.45 m; blob_filter.yaml's min_top_height), m
  // (default 1.45; 0 = never). It sets the detection's body extent, so sizes compare like
  // with like.
  float seated_max_top = 1.45f;
  // The ground point is taken below the body's centre, this far behind the visible
  // surface's centroid along the viewing ray (adult chest depth 0.20-0.25 m, so about half
  // of it; default 0.10 m). position_camera stays the measured centroid.
  float body_half_depth = 0.10f;  // m
  // A Haar upper body must look like one in depth, too: a head at the body's depth at the
  // box's top centre (at least haar_min_head_fraction of that patch within
  // haar_silhouette_band of the body's depth; dark hair returns no depth, so not all), and
  // beside the head, in the box's top corners, the room behind (on average at least
  // haar_min_background_fraction farther than the band, or no depth). A cabinet, a picture or
  // a lamp that fools the cascade is solid in those corners.
  bool haar_silhouette = true;               // (default true)
  float haar_silhouette_band = 0.3f;         // m (default 0.3, as appearance_depth_band)
  float haar_min_head_fraction = 0.2f;       // (default 0.2)
  float haar_min_background_fraction = 0.5f; // (default 0.5)
  // The upper-body layers (Haar, head-and-shoulders) also need a head of a head's size:
  // its breadth in depth (headBreadth, within haar_silhouette_band of the body's depth) at
  // most head_shoulders.max_head_width. A humanoid robot or a mannequin has a
  // head-and-shoulders outline that the cascade and the profile accept, with a head wider
  // than any person's (default false).
  bool upper_body_head_breadth = false;
  // A HOG hit that only our SVM makes (HogHit::own_model_only: OpenCV's default model,
  // trained on photographs of real people, does not pass) on a blob whose top is in view at a
  // standing adult's head height (at least hog.seated_max_top above the floor) also needs a
  // head of a head's size atop the window (headBreadth at most head_shoulders.max_head_width).
  // Our SVM learned people from our renders, where a person is a smooth shaded surface of a
  // person's size; so is a smooth object without a head. A lower top is a seated or bending
  // person's, whose head need not be the top. The head's run ends at a depth step as region
  // growing draws it (segmentation.robust edge_k, edge_c: a wall behind the head is not
  // part of it), and dark hair returns no depth, so a top with mostly no readings right
  // above it counts as a head (default false).
  bool own_model_head_breadth = false;
  // Non-maximum suppression: two detections closer than this on the floor are one person.
  float nms_ground_distance = 0.35f;  // m (default 0.35)
  MeasurementNoise noise;             // R of the reported ground point (sensor_model.h)
  // Appearance cue for the tracker's association: a hue-saturation histogram of the torso
  // (the band of the box between the shoulders and the hips), over the pixels within
  // appearance_depth_band of the person's depth only, so the background does not leak in.
  bool appearance = true;              // (default true)
  float appearance_depth_band = 0.3f;  // m (default 0.3)
};

struct PersonDetection {
  DetectorLayer layer = DetectorLayer::kHog;
  double confidence = 0.0;  // HOG: SVM margin; Haar: merged neighbour count; head-shoulders:
                            // shoulder / head width
  // The visible surface's centroid, optical frame (what the camera measured).
  Eigen::Vector3f position_camera = Eigen::Vector3f::Zero();
  // The ground point below the body's centre (body_half_depth behind the centroid), base_link.
  Eigen::Vector3f position_base = Eigen::Vector3f::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();       // of position_base, m^2; z unset
  cv::Rect bbox;     // full-image pixels
  // The metric body size and which part of the body it measures (body_extent.h): the blob's
  // extent for HOG, depth and head-and-shoulders detections, the box at its depth for Haar.
  BodyExtent extent = BodyExtent::kFullBody;
  BodySize size;
  int blob = -1;     // index into PersonDetectionResult::blobs.accepted; -1 for Haar
  cv::Mat appearance;  // torso histogram (8x8 CV_32F, L1 = 1); empty = none (see params)
};

struct DetectorTimings {  // ms, measured in the caller's thread
  double segmentation = 0.0;
  double filter = 0.0;  // blob extraction, splitting and the statistical filter
  double hog = 0.0;
  double haar = 0.0;    // request building, plus the cascade itself in synchronous mode
  double total = 0.0;
};

struct PersonDetectionResult {
  std::vector<PersonDetection> persons;     // the people: an image or depth classifier fired
  // emit_depth_only: accepted blobs no classifier confirmed, and blobs rejected only as too
  // narrow where the image's side cuts them (layer kDepth). No detections; sent along for
  // the tracker's support of confirmed tracks.
  std::vector<PersonDetection> unverified;
  BlobFilterResult blobs;
  std::vector<HogHit> hog;         // per accepted blob (score -inf if no window fitted)
  FloorEstimate floor;
  FloorTrackStatus floor_status;   // detect() only: how the floor was obtained
  // base_link <- optical as used for the positions: the prior's x, y and yaw on the floor's
  // height, pitch and roll (see detect()).
  Eigen::Isometry3f T_base_camera = Eigen::Isometry3f::Identity();
  bool haar_requested = false;     // a fallback request was submitted for this frame
  std::optional<uint64_t> haar_frame;  // frame of the Haar result used, if any
  DetectorTimings timings;
};

class PersonDetector {
 public:
  // `haar`: injected fallback detector (tests); empty = the cascade from params.haar.
  // Throws std::runtime_error when a model or cascade file cannot be loaded.
  explicit PersonDetector(const PersonDetectorParams& params, HaarDetectFn haar = {});

  // `bgr` CV_8UC3 registered to `depth` (CV_32FC1 metres, NaN invalid). `T_base_camera`:
  // the mounting prior (base_link <- optical) for the floor tracker; the reported base_link
  // positions use its x, y and yaw with the tracked floor's height, pitch and roll (without
  // a prior: camera straight above the origin, no yaw). `frame_id` must increase; `stamp`
  // (seconds) paces the floor tracker, whose state carries over between calls.
  // `prior_kind`: whether T_base_camera is tf (measured) or camera.yaml (FloorTracker).
  // Throws std::invalid_argument on mismatched image sizes or types.
  PersonDetectionResult detect(const cv::Mat& bgr, const cv::Mat& depth,
                               const CameraIntrinsics& intrinsics,
                               const std::optional<Eigen::Isometry3f>& T_base_camera,
                               uint64_t frame_id, double stamp,
                               PriorKind prior_kind = PriorKind::kConfigured);

  // The classifier layers alone (HOG, Haar fallback, NMS) on blobs that a blob filter has
  // already produced for this frame with `floor`: the nodelet graph's detector stage, where
  // segmentation and filtering run in their own nodelets. detect() = segment + filter +
  // classify. Timings for segmentation and filter are left 0. `stamp` (s) bounds the age of
  // an asynchronous Haar result (HaarParams::max_latency).
  PersonDetectionResult classify(const cv::Mat& bgr, const cv::Mat& depth,
                                 const CameraIntrinsics& intrinsics,
                                 const std::optional<Eigen::Isometry3f>& T_base_camera,
                                 const FloorEstimate& floor, BlobFilterResult blobs,
                                 uint64_t frame_id, double stamp);

  const PersonDetectorParams& params() const { return params_; }

  // Why the asynchronous Haar worker could not be put at idle priority; empty when it
  // was, or when there is no worker.
  std::string haarWorkerPriorityError() const;
  // The Haar fallback's counters (HaarStats::replaced: asynchronous requests replaced
  // before the worker took them); all zero without Haar.
  HaarStats haarStats() const;
  // HOG windows scored and reused (hog_reuse).
  HogReuseStats hogReuseStats() const { return hog_reuse_.stats(); }

 private:
  PersonDetection makeDetection(DetectorLayer layer, double confidence,
                                const Eigen::Vector3f& p_cam, const cv::Rect& bbox,
                                int blob) const;
  void setBlobSize(PersonDetection& d, const Blob& b) const;
  // A blob rejected only for being too narrow, in contact with the image's left or right
  // edge: a person partly out of view (emit_depth_only sends it as unverified).
  bool sideCutBody(const cv::Mat& depth, const RejectedBlob& r) const;
  // upper_body_head_breadth on: the head atop `upper_body` (pixels) at depth `z` is broader
  // than a person's.
  bool headTooBroad(const cv::Mat& depth, const CameraIntrinsics& k, const cv::Rect& upper_body,
                    float z) const;
  // own_model_head_breadth: a head of a head's size atop `hit`'s window on blob `b`, or a
  // blob top bounded by missing depth (dark hair) rather than by the room behind.
  bool ownModelHitHasHead(const cv::Mat& depth, const CameraIntrinsics& k, const HogHit& hit,
                          const Blob& b) const;
  // Regions the fallback looks at: accepted blobs HOG turned down, then rejected blobs that
  // may hide a person, nearest first, within haar_max_depth, at most haar_max_regions.
  std::vector<cv::Rect> haarRegions(const PersonDetectionResult& res) const;
  void headShouldersLayer(const cv::Mat& depth, const CameraIntrinsics& k,
                          std::vector<PersonDetection>& found,
                          const PersonDetectionResult& out) const;
  void haarLayer(const cv::Mat& bgr, const cv::Mat& depth, const CameraIntrinsics& k,
                 uint64_t frame_id, double stamp, std::vector<PersonDetection>& found,
                 PersonDetectionResult& out);
  // HOG on an accepted blob, with the second-chance windows (head dropout, unverified floor).
  HogHit classifyBlob(const cv::Mat& bgr, const cv::Mat& depth, const CameraIntrinsics& k,
                      const FloorEstimate& floor, const Blob& b);
  std::vector<PersonDetection> suppress(std::vector<PersonDetection> found) const;
  // `d` stands closer than nms_ground_distance on the floor to one of `others`.
  bool samePersonAsAny(const PersonDetection& d, const std::vector<PersonDetection>& others) const;
  static void checkImages(const cv::Mat& bgr, const cv::Mat& depth);
  void addAppearance(const cv::Mat& bgr, const cv::Mat& depth, PersonDetection& d);

  PersonDetectorParams params_;
  HogClassifier hog_;
  HogReuse hog_reuse_;
  std::unique_ptr<HaarFallback> haar_;
  SegmentationResult seg_;  // buffers reused across frames
  FloorTracker floor_tracker_;
  Eigen::Isometry3f T_base_camera_ = Eigen::Isometry3f::Identity();  // of the current frame
  FloorEstimate floor_;  // of the current frame
  cv::Mat appearance_mask_;  // full-size buffer; only each torso's region is written
  CameraMount2D mount_;
};

// The HOG scores at which the detector's decisions change: hit_threshold, the two retries'
// raised bars, and the head-and-shoulders layer's min_hog_margin_uncut (NaN when off).
std::vector<double> hogDecisionThresholds(const PersonDetectorParams& params);

// The depth test of a Haar upper-body box at depth `z` (see haar_silhouette).
bool upperBodySilhouette(const cv::Mat& depth, const cv::Rect& box, float z,
                         const PersonDetectorParams& params);

// Where a person standing in `blob` would appear (see HogClassifier), from the floor.
// `top_cut`: the blob's top is the image edge, not the head (borderContact); the 4-argument
// form takes a box starting at row <= 2 as cut.
PersonWindow personWindow(const Blob& blob, const FloorEstimate& floor,
                          const CameraIntrinsics& k, const PersonDetectorParams& params,
                          bool top_cut);
PersonWindow personWindow(const Blob& blob, const FloorEstimate& floor,
                          const CameraIntrinsics& k, const PersonDetectorParams& params);


}  // namespace pdt
