#include "param_loading.h"

#include <stdexcept>
#include <string>

namespace pdt {

namespace {

// ros::NodeHandle::param has no float overload; YAML numbers are doubles.
void readFloat(const ros::NodeHandle& nh, const std::string& key, float& value) {
  double v = value;
  nh.param(key, v, v);
  value = static_cast<float>(v);
}

}  // namespace

SegmentationParams loadSegmentationParams(const ros::NodeHandle& pnh) {
  SegmentationParams p;
  std::string mode = "robust";
  pnh.param("mode", mode, mode);
  if (mode == "paper") {
    p.mode = SegmentationMode::kPaper;
  } else if (mode == "robust") {
    p.mode = SegmentationMode::kRobust;
  } else {
    throw std::invalid_argument("segmentation mode '" + mode + "' is not paper or robust");
  }
  pnh.param("downsample", p.downsample, p.downsample);
  pnh.param("min_region_pixels", p.min_region_pixels, p.min_region_pixels);
  readFloat(pnh, "paper/static_threshold", p.paper.static_threshold);
  pnh.param("paper/tiles_x", p.paper.tiles_x, p.paper.tiles_x);
  pnh.param("paper/tiles_y", p.paper.tiles_y, p.paper.tiles_y);
  pnh.param("paper/levels", p.paper.levels, p.paper.levels);
  readFloat(pnh, "paper/min_class_entropy", p.paper.min_class_entropy);
  readFloat(pnh, "robust/max_depth", p.robust.max_depth);
  readFloat(pnh, "robust/edge_k", p.robust.edge_k);
  readFloat(pnh, "robust/edge_c", p.robust.edge_c);
  readFloat(pnh, "robust/floor_margin", p.robust.floor_margin);
  readFloat(pnh, "robust/floor_sigmas", p.robust.floor_sigmas);
  pnh.param("robust/walls/enabled", p.robust.walls.enabled, p.robust.walls.enabled);
  pnh.param("robust/walls/max_walls", p.robust.walls.max_walls, p.robust.walls.max_walls);
  readFloat(pnh, "robust/walls/min_area", p.robust.walls.min_area);
  readFloat(pnh, "robust/walls/min_width", p.robust.walls.min_width);
  readFloat(pnh, "robust/walls/min_height", p.robust.walls.min_height);
  pnh.param("floor/estimate", p.floor.estimate, p.floor.estimate);
  readFloat(pnh, "floor/prior_max_angle_deg", p.floor.prior_max_angle_deg);
  readFloat(pnh, "floor/prior_max_offset", p.floor.prior_max_offset);
  return p;
}

BlobFilterParams loadBlobFilterParams(const ros::NodeHandle& pnh) {
  BlobFilterParams p;
  readFloat(pnh, "max_distance", p.max_distance);
  readFloat(pnh, "min_area", p.min_area);
  readFloat(pnh, "min_height", p.min_height);
  readFloat(pnh, "max_height", p.max_height);
  readFloat(pnh, "min_width", p.min_width);
  readFloat(pnh, "max_width", p.max_width);
  readFloat(pnh, "split_width", p.split_width);
  readFloat(pnh, "max_group_width", p.max_group_width);
  readFloat(pnh, "min_top_height", p.min_top_height);
  readFloat(pnh, "max_top_height", p.max_top_height);
  readFloat(pnh, "min_aspect", p.min_aspect);
  readFloat(pnh, "split_bin", p.split_bin);
  readFloat(pnh, "split_min_separation", p.split_min_separation);
  readFloat(pnh, "split_min_prominence", p.split_min_prominence);
  return p;
}

}  // namespace pdt
