// Blob filter on human statistics (paper section 3.2): keeps blobs whose metric size and
// height above the floor fit a standing, seated or partially occluded person; splits blobs
// that hold several people side by side at their head-height valleys; reports every
// rejection with its reason so that a fallback detector can revisit those regions.
#pragma once

#include <vector>

#include "pdt/core/blob.h"

namespace pdt {

enum class BlobRejection {
  kNone = 0,
  kTooFar,      // centroid depth > max_distance
  kTooSmall,    // visible surface < min_area (point count too low for its distance)
  kTooShort,    // visible height < min_height
  kTooNarrow,   // width < min_width
  kTopTooLow,   // top below min_top_height: table, couch seat, clutter, low furniture
  kTopTooHigh,  // top above max_top_height: wall, door, shelf
  kTooTall,     // visible height > max_height
  kTooWide,     // wider than one person and not splittable into people
  kTooFlat,     // height / width < min_aspect
};
const char* toString(BlobRejection reason);

// Limits for a person seen by a Kinect at 0.5-8 m. Visible height and width are the blob's
// 1st-99th percentile extents; the floor cut takes the lowest ~5-10 cm of the legs.
struct BlobFilterParams {
  float max_distance = 8.0f;    // m, centroid depth (default 8)
  float min_area = 0.06f;       // m^2 visible surface (default 0.06: a half-hidden torso)
  float min_height = 0.4f;      // m visible (default 0.4: torso only, legs occluded)
  float max_height = 2.2f;      // m visible (default 2.2)
  float min_width = 0.15f;      // m (default 0.15: a person side-on, partly hidden)
  float max_width = 1.9f;       // m, arms spread: arm span ~ stature (default 1.9)
  float split_width = 0.55f;    // m; wider blobs are split when they show several heads (0.55)
  float max_group_width = 4.0f; // m; wider blobs are not split but rejected (default 4)
  float min_top_height = 0.95f; // m above floor (default 0.95: seated ~1.0-1.45 m)
  float max_top_height = 2.3f;  // m above floor (default 2.3)
  float min_aspect = 0.6f;      // visible height / width (default 0.6)
  // Splitting a wide blob: profile of the top height across the blob in `split_bin` bins;
  // heads are maxima at least `split_min_separation` apart rising `split_min_prominence`
  // above the valley between them (a head tops the shoulders by ~0.25 m).
  float split_bin = 0.04f;              // m (default 0.04)
  float split_min_separation = 0.3f;    // m (default 0.3)
  float split_min_prominence = 0.12f;   // m (default 0.12)
  // Beyond the outermost head, a part lower than min_top_height up to the blob's edge and at
  // least this wide is cut off as furniture, m (default 0 = off).
  float split_shelf_width = 0.0f;
  float split_shelf_reach = 0.35f;  // m; nothing nearer the head is cut (default 0.35)
};

struct RejectedBlob {
  Blob blob;
  BlobRejection reason = BlobRejection::kNone;
};

struct BlobFilterResult {
  std::vector<Blob> accepted;         // ids 0..n-1
  std::vector<RejectedBlob> rejected; // ids n..
  int split_blobs = 0;                // wide blobs that were split into people
};

// The first limit `blob` violates, or kNone. Height-above-floor limits apply only when the
// blob has a floor (top_height not NaN).
BlobRejection checkBlob(const Blob& blob, const BlobFilterParams& params);

// Cuts `blob` (a region of `seg`) at the valleys between head peaks: the first part keeps
// its label, the others get new labels (seg.num_regions grows). Returns the part count.
int splitBlob(SegmentationResult& seg, const Blob& blob, const BlobFilterParams& params);

// extractBlobs, splitting of blobs wider than split_width (kept whole if they show one head
// and pass checkBlob), then checkBlob on everything. Relabels `seg`.
BlobFilterResult filterBlobs(SegmentationResult& seg, const BlobFilterParams& params);
// The same with seg's blobs already measured by extractBlobs (the segmentation stage's
// message carries them): `measured` must hold one blob per label 1..seg.num_regions, in
// label order (measuredBlobsFit), else std::invalid_argument.
BlobFilterResult filterBlobs(SegmentationResult& seg, const BlobFilterParams& params,
                             std::vector<Blob> measured);
bool measuredBlobsFit(const SegmentationResult& seg, const std::vector<Blob>& measured);

}  // namespace pdt
