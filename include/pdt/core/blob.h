// 3D blobs: the regions of a segmentation with their metric statistics (mirrors msg/DepthBlob.msg).
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

#include "pdt/core/segmentation.h"

namespace pdt {

struct Blob {
  uint32_t id = 0;        // index within its frame's blob list
  int label = 0;          // region label in SegmentationResult::labels
  cv::Rect bbox;          // full-resolution pixel bounding box
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();  // mean point, m, optical frame
  float width = 0.0f;     // m: 1st-99th percentile extent along the horizontal image axis
  float height = 0.0f;    // m: 1st-99th percentile extent along "up" (floor normal or -y)
  float top_height = 0.0f;  // m above the floor of the 99th-percentile point; NaN: no floor
  float bottom_height = 0.0f;  // m above the floor of the 1st-percentile point; NaN: no floor
  float depth_min = 0.0f;   // m along the optical axis
  float depth_max = 0.0f;   // m
  uint32_t point_count = 0; // valid pixels, full-resolution equivalent (working px * ds^2)
  float area = 0.0f;        // m^2: visible surface, sum of pixel footprints z^2 ds^2/(fx fy)
};

// The directions blob extents are measured along: the floor normal and the image's x axis
// projected onto the floor, or camera -y and x when the floor is unknown.
struct BlobAxes {
  Eigen::Vector3f up{0.0f, -1.0f, 0.0f};
  Eigen::Vector3f across{1.0f, 0.0f, 0.0f};
  bool has_floor = false;
  float offset = 0.0f;  // floor offset: height above floor = up . p + offset
};
BlobAxes blobAxes(const FloorEstimate& floor);

// Whether a blob's box runs into the image edge above / below it. Real registered depth has
// an invalid band of 15-35 px along the edges, so "touches the edge" means: the box is within
// 8.5 % of the image height of that edge and between the two (over the box's columns) there
// is (almost) no valid depth.
struct BorderContact {
  bool top = false;
  bool bottom = false;
  bool left = false;   // the same test against the side edges (8.5 % of the image width)
  bool right = false;
};
// `depth`: CV_32FC1, NaN invalid.
BorderContact borderContact(const cv::Mat& depth, const cv::Rect& bbox);

// One blob per label 1..seg.num_regions that has pixels, ordered by label.
std::vector<Blob> extractBlobs(const SegmentationResult& seg);
// The same for the labels l with wanted[l] != 0 only (labels past wanted.size() are skipped).
std::vector<Blob> extractBlobs(const SegmentationResult& seg, const std::vector<uint8_t>& wanted);

}  // namespace pdt
