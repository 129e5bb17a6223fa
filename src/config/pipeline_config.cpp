#include "pdt/config/pipeline_config.h"

#include <cmath>
#include <stdexcept>

namespace pdt {

Eigen::Isometry3f CameraConfig::mounting() const {
  Eigen::Isometry3f T = mountingTransform(static_cast<float>(mount_height),
                                          static_cast<float>(mount_tilt_deg * M_PI / 180.0));
  T.translation().x() = static_cast<float>(mount_x);
  T.translation().y() = static_cast<float>(mount_y);
  return T;
}

CameraIntrinsics CameraConfig::fallbackFor(uint32_t width, uint32_t height) const {
  CameraIntrinsics k = fallback;
  if (width != 640 || height != 480) {  // the fallback is for 640x480; scale it
    k.fx *= width / 640.0f;
    k.cx = (k.cx + 0.5f) * width / 640.0f - 0.5f;
    k.fy *= height / 480.0f;
    k.cy = (k.cy + 0.5f) * height / 480.0f - 0.5f;
  }
  return k;
}

CameraConfig loadCameraConfig(const ParamReader& r) {
  CameraConfig c;
  r.get("base_frame", c.base_frame);
  r.get("mounting_source", c.mounting_source);
  if (c.mounting_source != "tf" && c.mounting_source != "params" && c.mounting_source != "none") {
    throw std::invalid_argument("mounting_source '" + c.mounting_source +
                                "' is not tf, params or none");
  }
  r.get("fallback_fx", c.fallback.fx);
  r.get("fallback_fy", c.fallback.fy);
  r.get("fallback_cx", c.fallback.cx);
  r.get("fallback_cy", c.fallback.cy);
  r.get("mount_x", c.mount_x);
  r.get("mount_y", c.mount_y);
  r.get("mount_height", c.mount_height);
  r.get("mount_tilt_deg", c.mount_tilt_deg);
  return c;
}

SegmentationParams loadSegmentationParams(const ParamReader& r) {
  SegmentationParams p;
  std::string mode = "robust";
  r.get("mode", mode);
  if (mode == "paper") {
    p.mode = SegmentationMode::kPaper;
  } else if (mode == "robust") {
    p.mode = SegmentationMode::kRobust;
  } else {
    throw std::invalid_argument("segmentation mode '" + mode + "' is not paper or robust");
  }
  r.get("downsample", p.downsample);
  r.get("working_width", p.working_width);
  r.get("min_region_pixels", p.min_region_pixels);
  r.get("paper/static_threshold", p.paper.static_threshold);
  r.get("paper/tiles_x", p.paper.tiles_x);
  r.get("paper/tiles_y", p.paper.tiles_y);
  r.get("paper/levels", p.paper.levels);
  r.get("paper/min_class_entropy", p.paper.min_class_entropy);
  r.get("robust/max_depth", p.robust.max_depth);
  r.get("robust/edge_k", p.robust.edge_k);
  r.get("robust/edge_c", p.robust.edge_c);
  r.get("robust/bridge_invalid", p.robust.bridge_invalid);
  if (p.robust.bridge_invalid < 0 || p.robust.bridge_invalid > 8) {
    throw std::invalid_argument("segmentation robust/bridge_invalid must be 0..8 working "
                                "pixels, not " + std::to_string(p.robust.bridge_invalid));
  }
  r.get("robust/floor_margin", p.robust.floor_margin);
  r.get("robust/floor_sigmas", p.robust.floor_sigmas);
  r.get("robust/walls/enabled", p.robust.walls.enabled);
  r.get("robust/walls/max_walls", p.robust.walls.max_walls);
  r.get("robust/walls/min_area", p.robust.walls.min_area);
  r.get("robust/walls/min_width", p.robust.walls.min_width);
  r.get("robust/walls/min_height", p.robust.walls.min_height);
  r.get("floor/estimate", p.floor.estimate);
  r.get("floor/max_tilt_deg", p.floor.max_tilt_deg);
  r.get("floor/min_camera_height", p.floor.min_camera_height);
  r.get("floor/max_camera_height", p.floor.max_camera_height);
  r.get("floor/min_inliers", p.floor.min_inliers);
  r.get("floor/max_below_fraction", p.floor.max_below_fraction);
  r.get("floor/ransac_iterations", p.floor.ransac.iterations);
  FloorTrackerParams& t = p.floor_tracking;
  r.get("floor/tracking/prior_sigma_height", t.prior_sigma_height);
  r.get("floor/tracking/prior_sigma_angle_deg", t.prior_sigma_angle_deg);
  r.get("floor/tracking/fit_sigma_height", t.fit_sigma_height);
  r.get("floor/tracking/fit_sigma_angle_deg", t.fit_sigma_angle_deg);
  r.get("floor/tracking/drift_height", t.drift_height);
  r.get("floor/tracking/drift_angle_deg", t.drift_angle_deg);
  r.get("floor/tracking/gate_chi2", t.gate_chi2);
  r.get("floor/tracking/reinit_after", t.reinit_after);
  r.get("floor/tracking/hold_time", t.hold_time);
  return p;
}

BlobFilterParams loadBlobFilterParams(const ParamReader& r) {
  BlobFilterParams p;
  r.get("max_distance", p.max_distance);
  r.get("min_area", p.min_area);
  r.get("min_height", p.min_height);
  r.get("max_height", p.max_height);
  r.get("min_width", p.min_width);
  r.get("max_width", p.max_width);
  r.get("split_width", p.split_width);
  r.get("max_group_width", p.max_group_width);
  r.get("min_top_height", p.min_top_height);
  r.get("max_top_height", p.max_top_height);
  r.get("min_aspect", p.min_aspect);
  r.get("split_bin", p.split_bin);
  r.get("split_min_separation", p.split_min_separation);
  r.get("split_min_prominence", p.split_min_prominence);
  r.get("split_shelf_width", p.split_shelf_width);
  r.get("split_shelf_reach", p.split_shelf_reach);
  return p;
}

TrackerParams loadTrackerParams(const ParamReader& r) {
  TrackerParams p;
  std::string mode = "global";
  r.get("association_mode", mode);
  if (mode == "paper") {
    p.association.mode = AssociationMode::kPaper;
  } else if (mode == "global") {
    p.association.mode = AssociationMode::kGlobal;
  } else {
    throw std::invalid_argument("association_mode '" + mode + "' is not paper or global");
  }
  AssociationParams& a = p.association;
  r.get("max_distance", a.max_distance);
  r.get("size_gate", a.size_gate);
  r.get("paper_size_gate", a.paper_size_gate);
  r.get("paper_gate_base", a.paper_gate_base);
  r.get("paper_max_speed", a.paper_max_speed);
  r.get("chi2_gate", a.chi2_gate);
  r.get("size_weight", a.size_weight);
  r.get("model_rate", a.model_rate);
  LifecycleParams& l = p.lifecycle;
  r.get("confirm_hits", l.confirm_hits);
  r.get("confirm_window", l.confirm_window);
  r.get("tentative_timeout", l.tentative_timeout);
  r.get("confirmed_timeout", l.confirmed_timeout);
  r.get("reid_window", l.reid_window);
  ReidParams& g = p.reid;
  r.get("reid_gallery", g.enabled);
  r.get("reid_memory", g.memory);
  r.get("reid_max_appearance_distance", g.max_appearance_distance);
  r.get("reid_reach_base", g.reach_base);
  r.get("reid_max_speed", g.max_speed);
  r.get("reid_min_hits", g.min_hits);
  r.get("reid_ambiguity_margin", g.ambiguity_margin);
  r.get("reid_relink_coasting", g.relink_coasting);
  r.get("coast_velocity_tau", l.coast_velocity_tau);
  r.get("duplicate_distance", l.duplicate_distance);
  r.get("unverified_support_time", l.unverified_support_time);
  r.get("report_coast_time", l.report_coast_time);
  r.get("sigma_a", p.motion.sigma_a);
  r.get("initial_sigma_v", p.motion.initial_sigma_v);
  r.get("max_speed", p.motion.max_speed);
  r.get("depth_noise_coeff", p.measurement.depth_coeff);
  r.get("lateral_noise_base", p.measurement.lateral_base);
  r.get("lateral_noise_per_m", p.measurement.lateral_per_m);
  r.get("body_noise", p.measurement.body);
  FieldOfView& f = p.fov;
  r.get("fov_margin_deg", f.margin_deg);
  r.get("fov_margin_range", f.margin_range);
  r.get("ego_motion", p.ego_motion);
  r.get("odometry_noise", p.odometry_noise_enabled);
  r.get("use_detection_covariance", p.use_detection_covariance);
  r.get("max_odometry_speed", p.max_odometry_speed);
  r.get("max_time_gap", p.max_time_gap);
  return p;
}

TrackerNodeOptions loadTrackerNodeOptions(const ParamReader& r) {
  TrackerNodeOptions o;
  r.get("base_frame", o.base_frame);
  r.get("odom_frame", o.odom_frame);
  r.get("use_tf_odom", o.use_tf_odom);
  r.get("tf_timeout", o.tf_timeout);
  r.get("odom_extrapolate_time", o.odom_extrapolate_time);
  r.get("odom_stale_time", o.odom_stale_time);
  r.get("reset_backwards_time", o.reset_backwards_time);
  r.get("estimate_includes_coasting", o.estimate_includes_coasting);
  r.get("estimate_max_position_sd", o.estimate_max_position_sd);
  if (!(o.estimate_max_position_sd > 0.0)) {
    throw std::invalid_argument("estimate_max_position_sd must be > 0 (.inf = no limit)");
  }
  r.get("engage_settle_time", o.engagement.settle_time);
  r.get("engage_switch_margin", o.engagement.switch_margin);
  r.get("engage_lost_wait", o.engagement.lost_wait);
  if (!(o.engagement.settle_time >= 0.0) || !std::isfinite(o.engagement.settle_time)) {
    throw std::invalid_argument("engage_settle_time must be finite and >= 0 (0 = never switch)");
  }
  if (!(o.engagement.switch_margin >= 0.0)) {
    throw std::invalid_argument("engage_switch_margin must be >= 0");
  }
  if (!(o.engagement.lost_wait >= 0.0)) {
    throw std::invalid_argument("engage_lost_wait must be >= 0 (.inf = wait for that person)");
  }
  return o;
}

PersonDetectorParams loadPersonDetectorParams(const ParamReader& r) {
  PersonDetectorParams p;
  std::string model = "opencv_default";
  r.get("hog/model", model);
  if (model == "opencv_default") {
    p.hog.model = HogModel::kOpenCvDefault;
  } else if (model == "file") {
    p.hog.model = HogModel::kFile;
  } else if (model == "both") {
    p.hog.model = HogModel::kBoth;
  } else {
    throw std::invalid_argument("hog/model '" + model + "' is not opencv_default, file or both");
  }
  r.get("hog/model_path", p.hog.model_path);
  r.get("hog/hit_threshold", p.hog.hit_threshold);
  r.get("hog/stop_at_first_hit", p.hog.stop_at_first_hit);
  r.get("hog/other_scales_min_score", p.hog.other_scales_min_score);
  r.get("hog/search_strides", p.hog.search_strides);
  r.get("hog/seated_model_path", p.hog.seated_model_path);
  r.get("hog/seated_hit_threshold", p.hog.seated_hit_threshold);
  r.get("hog/seated_max_top", p.hog.seated_max_top);
  r.get("hog/depth_model_path", p.hog.depth_model_path);
  r.get("hog/depth_hit_threshold", p.hog.depth_hit_threshold);
  r.get("hog_reuse/max_grey_step", p.hog_reuse.max_grey_step);
  r.get("hog_reuse/max_window_shift", p.hog_reuse.max_window_shift);
  r.get("hog_reuse/max_age", p.hog_reuse.max_age);
  r.get("hog_reuse/min_margin", p.hog_reuse.min_margin);
  r.get("haar/cascade_path", p.haar.cascade_path);
  r.get("haar/asynchronous", p.haar.asynchronous);
  r.get("haar/idle_priority", p.haar.idle_priority);
  r.get("haar/max_latency", p.haar.max_latency);
  r.get("haar/scale_factor", p.haar.scale_factor);
  r.get("haar/min_neighbors", p.haar.min_neighbors);
  r.get("haar/max_region_side", p.haar.max_region_side);
  r.get("haar/min_size", p.haar.min_size);
  r.get("haar/reuse_max_grey_step", p.haar.reuse_max_grey_step);
  r.get("haar/reuse_max_age", p.haar.reuse_max_age);
  if (!(p.haar.reuse_max_grey_step >= 0.0) || !(p.haar.reuse_max_age >= 0.0)) {
    throw std::invalid_argument("haar/reuse_max_grey_step and haar/reuse_max_age must be >= 0");
  }
  r.get("use_haar", p.use_haar);
  r.get("emit_depth_only", p.emit_depth_only);
  r.get("default_person_height", p.default_person_height);
  r.get("max_person_height", p.max_person_height);
  std::string haar_gate = p.haar_gate == HaarGate::kBlob ? "blob" : "frame";
  r.get("haar_gate", haar_gate);
  if (haar_gate != "frame" && haar_gate != "blob") {
    throw std::invalid_argument("haar_gate must be frame or blob, not '" + haar_gate + "'");
  }
  p.haar_gate = haar_gate == "blob" ? HaarGate::kBlob : HaarGate::kFrame;
  r.get("haar_region_pad", p.haar_region_pad);
  r.get("haar_max_depth", p.haar_max_depth);
  r.get("haar_max_regions", p.haar_max_regions);
  r.get("haar_min_width_m", p.haar_min_width_m);
  r.get("haar_max_width_m", p.haar_max_width_m);
  r.get("head_dropout_height", p.head_dropout_height);
  r.get("head_dropout_min_top", p.head_dropout_min_top);
  r.get("head_dropout_margin", p.head_dropout_margin);
  r.get("min_head_top", p.min_head_top);
  r.get("unverified_floor_retry", p.unverified_floor_retry);
  r.get("seated_max_top", p.seated_max_top);
  r.get("haar_silhouette", p.haar_silhouette);
  r.get("haar_silhouette_band", p.haar_silhouette_band);
  r.get("haar_min_head_fraction", p.haar_min_head_fraction);
  r.get("haar_min_background_fraction", p.haar_min_background_fraction);
  r.get("upper_body_head_breadth", p.upper_body_head_breadth);
  r.get("own_model_head_breadth", p.own_model_head_breadth);
  r.get("body_half_depth", p.body_half_depth);
  r.get("unverified_floor_margin", p.unverified_floor_margin);
  HeadShouldersParams& hs = p.head_shoulders;
  r.get("head_shoulders/enabled", hs.enabled);
  r.get("head_shoulders/max_depth", hs.max_depth);
  r.get("head_shoulders/min_hog_margin_uncut", hs.min_hog_margin_uncut);
  r.get("head_shoulders/peak_window", hs.peak_window);
  r.get("head_shoulders/min_head_rise", hs.min_head_rise);
  r.get("head_shoulders/peak_bin", hs.peak_bin);
  r.get("head_shoulders/max_peaks", hs.max_peaks);
  if (hs.peak_window > 0.0f && !(hs.peak_bin > 0.0f)) {
    throw std::invalid_argument("head_shoulders/peak_bin must be > 0 when peak_window is set");
  }
  r.get("head_shoulders/head_band", hs.head_band);
  r.get("head_shoulders/shoulder_begin", hs.shoulder_begin);
  r.get("head_shoulders/shoulder_end", hs.shoulder_end);
  r.get("head_shoulders/min_head_width", hs.min_head_width);
  r.get("head_shoulders/max_head_width", hs.max_head_width);
  r.get("head_shoulders/min_shoulder_width", hs.min_shoulder_width);
  r.get("head_shoulders/max_shoulder_width", hs.max_shoulder_width);
  r.get("head_shoulders/min_ratio", hs.min_ratio);
  r.get("head_shoulders/max_head_offset", hs.max_head_offset);
  r.get("head_shoulders/min_top_height", hs.min_top_height);
  r.get("nms_ground_distance", p.nms_ground_distance);
  r.get("appearance", p.appearance);
  r.get("appearance_depth_band", p.appearance_depth_band);
  r.get("depth_noise_coeff", p.noise.depth_coeff);
  r.get("lateral_noise_base", p.noise.lateral_base);
  r.get("lateral_noise_per_m", p.noise.lateral_per_m);
  r.get("body_noise", p.noise.body);
  return p;
}

namespace {

YamlParams yamlFiles(const std::string& dir, std::initializer_list<const char*> names) {
  std::vector<std::string> files;
  for (const char* n : names) files.push_back(dir + "/" + n);
  return YamlParams(files);
}

}  // namespace

DepthRange loadDepthRange(const ParamReader& r) {
  DepthRange d;
  r.get("min_depth", d.min_depth);
  r.get("max_depth", d.max_depth);
  return d;
}

PipelineConfig loadPipelineConfig(const std::string& dir) {
  PipelineConfig c;
  c.config_dir = dir;
  c.camera = loadCameraConfig(yamlFiles(dir, {"camera.yaml"}));
  c.depth_range = loadDepthRange(yamlFiles(dir, {"depth_metric.yaml"}));
  c.detector = loadPersonDetectorParams(yamlFiles(dir, {"camera.yaml", "person_detector.yaml"}));
  c.detector.segmentation =
      loadSegmentationParams(yamlFiles(dir, {"camera.yaml", "segmentation.yaml"}));
  c.detector.filter = loadBlobFilterParams(yamlFiles(dir, {"camera.yaml", "blob_filter.yaml"}));
  const YamlParams tracker = yamlFiles(dir, {"tracker.yaml"});
  c.tracker = loadTrackerParams(tracker);
  c.node = loadTrackerNodeOptions(tracker);
  for (std::string* model : {&c.detector.hog.model_path, &c.detector.hog.seated_model_path,
                             &c.detector.hog.depth_model_path}) {
    if (!model->empty() && model->front() != '/') *model = dir + "/../" + *model;
  }
  return c;
}

}  // namespace pdt
