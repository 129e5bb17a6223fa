// pdt_offline: the core pipeline over a bag, synchronously, without a ROS master; writes
// the folder described in doc/runner_output.md (and optionally a bag of the outputs).
//   pdt_offline BAG --out DIR [options]      (pdt_offline --help lists them)
// Exit codes: 0 done, 1 bad arguments or configuration, 2 missing or corrupt bag,
// 3 nothing processed (no depth or rgb topic, no depth/rgb pairs, every frame skipped),
// 4 the bag is corrupt part-way (the frames before the damage processed, outputs written).
#include <opencv2/core/utility.hpp>
#include <ros/time.h>
#include <rosbag/bag.h>

#include <chrono>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "bag_input.h"
#include "pdt/TrackedPersonArray.h"
#include "pipeline.h"
#include "progress.h"
#include "run_output.h"
#include "pdt/ros/tracker_msgs.h"

#ifndef PDT_CONFIG_DIR
#define PDT_CONFIG_DIR "config"
#endif

namespace {

struct Options {
  std::string bag, out, bag_out, config_dir = PDT_CONFIG_DIR;
  std::string variant = "integrated", segmentation_mode, association;
  pdt::BagTopics topics;
  pdt::TopicGiven given;
  double pair_tolerance_ms = 20.0;
  std::optional<double> stamp_offset_ms;
  double max_stamp_offset_ms = 2000.0;
  long max_frames = -1;
  long stride = 1;
  bool quiet = false, haar_async = false;
};

void usage(std::FILE* f) {
  const pdt::BagTopics t;
  std::fprintf(f,
      "usage: pdt_offline BAG --out DIR [options]\n"
      "Runs pdt's detector and tracker over BAG frame by frame (no ROS master) and writes\n"
      "DIR/{frames,detections,tracks,timings,estimate}.csv and run.json (doc/runner_output.md).\n\n"
      "  --out DIR               output folder (required; created)\n"
      "  --variant V             integrated | seg_hog | haar | hog_full (default integrated)\n"
      "  --config-dir DIR        stage YAML files (default %s)\n"
      "  --segmentation-mode M   paper | robust (overrides segmentation.yaml)\n"
      "  --association A         paper | global (overrides tracker.yaml)\n"
      "  --haar-async            run the Haar fallback in its worker thread as the nodelet\n"
      "                          does (default: synchronous, deterministic)\n"
      "  --rgb-topic T           default %s\n"
      "  --depth-topic T         default %s\n"
      "  --camera-info-topic T   default %s\n"
      "  --odom-topic T          default %s\n"
      "                          A default topic the bag lacks is replaced by one found by\n"
      "                          type: depth = sensor_msgs/Image in 16UC1/mono16/32FC1, rgb =\n"
      "                          one in rgb8/bgr8/mono8/bayer_*8, camera_info = a CameraInfo\n"
      "                          of the depth image's frame and size (none: camera.yaml's\n"
      "                          intrinsics), odom = nav_msgs/Odometry (none: tracking\n"
      "                          without ego-motion). A topic given here is never replaced.\n"
      "  --pair-tolerance MS     max |stamp difference - offset| of a depth/RGB pair\n"
      "                          (default 20)\n"
      "  --stamp-offset MS       rgb minus depth stamp of simultaneous images (default:\n"
      "                          estimated from the stamps, the offset pairing the most)\n"
      "  --max-stamp-offset MS   largest offset the estimate considers (default 2000)\n"
      "  --max-frames N          stop after N processed frames\n"
      "  --stride N              process every Nth RGB-D frame only (default 1; the slow\n"
      "                          full-frame baselines use it on long splits)\n"
      "  --bag-out FILE          also write /pdt/detections, /pdt/tracks and\n"
      "                          /mbot_person_estimated_data to this bag\n"
      "  --quiet                 no progress bar, warnings or summary\n"
      "  --help                  this text\n"
      "Exit codes: 0 done, 1 bad arguments or configuration, 2 missing or corrupt bag\n"
      "  (not a bag, no index: the message gives the `rosbag reindex` that repairs it),\n"
      "  3 nothing processed (no depth or rgb topic, no depth/rgb pairs, every frame\n"
      "  skipped; the message says which), 4 the bag is corrupt part-way: the frames\n"
      "  before the damage are processed and written, run.json has read_error.\n",
      PDT_CONFIG_DIR, t.rgb.c_str(), t.depth.c_str(), t.camera_info.c_str(), t.odom.c_str());
}

// Returns 0 to go on, else the exit code.
int parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string& dst) {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      dst = argv[++i];
    };
    std::string v;
    if (a == "--help" || a == "-h") {
      usage(stdout);
      return -1;
    } else if (a == "--out") { value(o.out);
    } else if (a == "--bag-out") { value(o.bag_out);
    } else if (a == "--config-dir") { value(o.config_dir);
    } else if (a == "--variant") { value(o.variant);
    } else if (a == "--segmentation-mode") { value(o.segmentation_mode);
    } else if (a == "--association") { value(o.association);
    } else if (a == "--rgb-topic") { value(o.topics.rgb); o.given.rgb = true;
    } else if (a == "--depth-topic") { value(o.topics.depth); o.given.depth = true;
    } else if (a == "--camera-info-topic") { value(o.topics.camera_info); o.given.camera_info = true;
    } else if (a == "--odom-topic") { value(o.topics.odom); o.given.odom = true;
    } else if (a == "--pair-tolerance") { value(v); o.pair_tolerance_ms = std::stod(v);
    } else if (a == "--stamp-offset") { value(v); o.stamp_offset_ms = std::stod(v);
    } else if (a == "--max-stamp-offset") { value(v); o.max_stamp_offset_ms = std::stod(v);
    } else if (a == "--stride") { value(v); o.stride = std::max(1L, std::stol(v));
    } else if (a == "--max-frames") { value(v); o.max_frames = std::stol(v);
    } else if (a == "--haar-async") { o.haar_async = true;
    } else if (a == "--quiet") { o.quiet = true;
    } else if (!a.empty() && a[0] == '-') { throw std::invalid_argument("unknown option " + a);
    } else if (o.bag.empty()) { o.bag = a;
    } else { throw std::invalid_argument("more than one BAG given: " + a);
    }
  }
  if (o.bag.empty() || o.out.empty()) throw std::invalid_argument("BAG and --out are required");
  if (!pdt::variantFromString(o.variant)) throw std::invalid_argument("unknown variant " + o.variant);
  if (!o.segmentation_mode.empty() && o.segmentation_mode != "paper" && o.segmentation_mode != "robust")
    throw std::invalid_argument("--segmentation-mode must be paper or robust");
  if (!o.association.empty() && o.association != "paper" && o.association != "global")
    throw std::invalid_argument("--association must be paper or global");
  if (!(o.pair_tolerance_ms >= 0.0)) throw std::invalid_argument("--pair-tolerance must be >= 0");
  if (!(o.max_stamp_offset_ms >= 0.0)) throw std::invalid_argument("--max-stamp-offset must be >= 0");
  if (o.stamp_offset_ms && !std::isfinite(*o.stamp_offset_ms))
    throw std::invalid_argument("--stamp-offset must be a number");
  return 0;
}

std::string absolute(const std::string& path) {
  char buf[PATH_MAX];
  return ::realpath(path.c_str(), buf) ? std::string(buf) : path;
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

constexpr int kExitCorruptBag = 2;
constexpr int kExitNothingProcessed = 3;
constexpr int kExitPartial = 4;

// The bag's topics, for messages saying what is missing.
void printBagTopics(const pdt::BagInput& input) {
  std::fprintf(stderr, "  the bag has:\n");
  for (const pdt::BagTopicInfo& t : input.bagTopics()) {
    std::fprintf(stderr, "    %-50s %s, %zu msgs", t.name.c_str(), t.type.c_str(), t.messages);
    if (t.compressed) std::fprintf(stderr, " (sensor_msgs/CompressedImage, decoded)");
    if (!t.encoding.empty()) std::fprintf(stderr, ", %s", t.encoding.c_str());
    if (t.width > 0) std::fprintf(stderr, " %ux%u", t.width, t.height);
    if (!t.frame_id.empty()) std::fprintf(stderr, " in %s", t.frame_id.c_str());
    std::fprintf(stderr, "\n");
  }
}

void printSelection(const pdt::BagInput& input) {
  const pdt::TopicSelection& s = input.selection();
  const std::pair<const char*, const pdt::SelectedTopic*> roles[] = {
      {"depth", &s.depth}, {"rgb", &s.rgb}, {"camera_info", &s.camera_info}, {"odom", &s.odom}};
  for (const auto& [role, t] : roles) {
    std::fprintf(stderr, "topic %-12s %s (%s)\n", role, pdt::topicOrNone(t->name).c_str(),
                 t->how.c_str());
  }
}

// The stamp offset line, and the warning when it exceeds the tolerance.
void printPairing(const pdt::BagInput& input) {
  const pdt::StampOffset& o = input.stampOffset();
  const pdt::InputCounts& c = input.counts();
  const double tol_ms = input.pairTolerance() * 1e3;
  std::fprintf(stderr, "pairing            rgb - depth stamp offset %+.1f ms (%s); %zu of %zu "
               "depth frames paired within +-%.0f ms of it\n",
               o.offset * 1e3, input.offsetGiven() ? "given" : "estimated", input.pairs(),
               c.depth, tol_ms);
  if (std::abs(o.offset) * 1e3 > tol_ms) {
    std::fprintf(stderr,
                 "WARNING: rgb and depth stamps are %+.1f ms apart, more than the %.0f ms pair "
                 "tolerance: pairing each depth image with the rgb image stamped %+.1f ms "
                 "from it (--stamp-offset to set the offset)\n",
                 o.offset * 1e3, tol_ms, o.offset * 1e3);
    if (!input.offsetGiven() && o.runner_up_support > 0 &&
        o.runner_up_support * 10 >= o.support * 9) {
      std::fprintf(stderr, "WARNING: offset %+.1f ms pairs nearly as many frames (%zu vs %zu): "
                   "the stamps cannot tell them apart\n",
                   o.runner_up * 1e3, o.runner_up_support, o.support);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  try {
    if (parse(argc, argv, opt) != 0) return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pdt_offline: %s (see --help)\n", e.what());
    return 1;
  }
  ros::Time::init();
  cv::setNumThreads(1);  // deterministic and comparable with the nodelets' one-thread budget
  const pdt::Variant variant = *pdt::variantFromString(opt.variant);
  pdt::PipelineConfig config;
  try {
    config = pdt::loadPipelineConfig(opt.config_dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pdt_offline: configuration: %s\n", e.what());
    return 1;
  }
  if (!opt.segmentation_mode.empty()) {
    config.detector.segmentation.mode = opt.segmentation_mode == "paper"
                                            ? pdt::SegmentationMode::kPaper
                                            : pdt::SegmentationMode::kRobust;
  }
  if (!opt.association.empty()) {
    config.tracker.association.mode = opt.association == "paper" ? pdt::AssociationMode::kPaper
                                                                 : pdt::AssociationMode::kGlobal;
  }
  config.detector.haar.asynchronous = opt.haar_async;

  std::unique_ptr<pdt::BagInput> input;
  pdt::OdometryHistory odometry(pdt::OdometryHistoryParams{
      config.node.odom_stale_time, config.node.reset_backwards_time,
      std::numeric_limits<double>::infinity(), config.node.odom_extrapolate_time});
  pdt::BagInputOptions input_options;
  input_options.topics = opt.topics;
  input_options.given = opt.given;
  input_options.pair_tolerance = opt.pair_tolerance_ms * 1e-3;
  if (opt.stamp_offset_ms) input_options.stamp_offset = *opt.stamp_offset_ms * 1e-3;
  input_options.max_stamp_offset = opt.max_stamp_offset_ms * 1e-3;
  try {
    input = std::make_unique<pdt::BagInput>(opt.bag, input_options);
    if (!opt.quiet) printSelection(*input);
    if (!input->problem().empty()) {
      if (!opt.quiet && input->stampOffset().valid && input->counts().depth > 0 &&
          input->counts().rgb > 0) {
        printPairing(*input);
      }
      std::fprintf(stderr, "pdt_offline: nothing to process in %s: %s\n", opt.bag.c_str(),
                   input->problem().c_str());
      printBagTopics(*input);
      return kExitNothingProcessed;
    }
    if (!opt.quiet) printPairing(*input);
    input->loadOdometry(odometry);
    input->loadStaticTransforms();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pdt_offline: %s\n", e.what());
    return kExitCorruptBag;
  }
  std::unique_ptr<pdt::Pipeline> pipeline;
  std::unique_ptr<pdt::RunWriter> writer;
  rosbag::Bag bag_out;
  try {
    pipeline = std::make_unique<pdt::Pipeline>(config, variant, *input);
    writer = std::make_unique<pdt::RunWriter>(opt.out);
    if (!opt.bag_out.empty()) {
      bag_out.open(opt.bag_out, rosbag::bagmode::Write);
      bag_out.setCompression(rosbag::compression::LZ4);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pdt_offline: %s\n", e.what());
    return 1;
  }
  if (odometry.empty() && !opt.quiet) {
    const std::string& odom = input->topics().odom;
    std::fprintf(stderr, "WARNING: no odometry (%s): tracking without ego-motion\n",
                 odom.empty() ? input->selection().odom.how.c_str()
                              : ("no usable message on " + odom).c_str());
  }

  const std::size_t strided = (input->pairs() + opt.stride - 1) / opt.stride;
  const std::size_t total = opt.max_frames >= 0
      ? std::min<std::size_t>(strided, static_cast<std::size_t>(opt.max_frames))
      : strided;
  pdt::ProgressBar bar(total, !opt.quiet);
  pdt::RunSummary summary;
  std::map<std::string, std::size_t> mounting_used;
  std::map<std::string, std::size_t> floor_sources;  // floor tracker state per frame
  std::size_t floor_disagreements = 0;
  std::string last_disagreement;
  std::size_t camera_info_frames = 0;
  const auto t0 = std::chrono::steady_clock::now();
  std::uint64_t index = 0;
  std::uint64_t seen = 0;
  try {
    input->forEachFrame([&](const pdt::RgbdFrame& frame) {
      if (seen++ % static_cast<std::uint64_t>(opt.stride) != 0) return true;
      const pdt::OdometryInput odom = odometry.at(frame.depth->header.stamp.toSec());
      std::string skip;
      const auto out = pipeline->process(frame, odom, index, skip);
      if (!out) {
        if (summary.skipped[skip]++ == 0 && !opt.quiet) {
          std::fprintf(stderr, "\nwarning: frame at %.3f skipped: %s (further ones counted)\n",
                       frame.depth->header.stamp.toSec(), skip.c_str());
        }
        return true;
      }
      const pdt::Tracker& tracker = pipeline->session().tracker();
      const double now = frame.depth->header.stamp.toSec();
      writer->write(out->record, out->detections, tracker.tracks(), now);
      if (out->record.tracked) {
        const pdt::TrackingSession& session = pipeline->session();
        writer->writeEstimate(out->record, *session.estimate(out->detections.header),
                              session.engagedId());
      }
      summary.addFrame(out->record, out->detections, tracker.tracks());
      if (!odom.valid) ++summary.notes["no odometry"];
      if (out->depth_valid_pixels == 0) ++summary.notes["no valid depth"];
      if (out->outcome == pdt::FrameOutcome::kOutOfOrder) ++summary.notes["out-of-order"];
      if (out->outcome == pdt::FrameOutcome::kReset) ++summary.notes["tracker resets"];
      ++mounting_used[out->mounting];
      if (out->record.floor) {
        const pdt::FloorTrackStatus& fs = *out->record.floor;
        ++floor_sources[pdt::floorSourceName(fs.source)];
        if (fs.prior_disagrees) {
          ++floor_disagreements;
          last_disagreement = pdt::describeFloorVsPrior(fs);
        }
      }
      camera_info_frames += out->camera_info_used ? 1 : 0;
      if (bag_out.isOpen()) {
        const ros::Time stamp = frame.depth->header.stamp;
        bag_out.write("/pdt/detections", stamp, out->detections);
        if (out->record.tracked) {
          pdt::TrackedPersonArray tracks;
          tracks.header = out->detections.header;
          for (const pdt::Track& t : tracker.tracks()) {
            tracks.tracks.emplace_back();
            pdt::tracker_msgs::fillTrackedPerson(tracks.tracks.back(), t, t.kf.x, t.kf.P, now);
          }
          bag_out.write("/pdt/tracks", stamp, tracks);
          bag_out.write("/mbot_person_estimated_data", stamp,
                        *pipeline->session().estimate(tracks.header));
        }
      }
      ++index;
      bar.update(index);
      return opt.max_frames < 0 || static_cast<long>(index) < opt.max_frames;
    }, [&](const std::string& reason, double stamp) {
      if (!opt.quiet) {
        std::fprintf(stderr, "\nwarning: frame at %.3f skipped: %s (further ones counted)\n",
                     stamp, reason.c_str());
      }
    });
  } catch (const std::exception& e) {
    bar.finish(index);
    std::fprintf(stderr, "pdt_offline: reading %s failed after %llu frames: %s\n",
                 opt.bag.c_str(), static_cast<unsigned long long>(index), e.what());
    return kExitCorruptBag;
  }
  bar.finish(index);
  const std::string& read_error = input->readError();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (bag_out.isOpen()) bag_out.close();

  const pdt::InputCounts& c = input->counts();
  for (const auto& [reason, n] : c.skipped) summary.skipped[reason] += n;
  const bool segments = variant == pdt::Variant::kIntegrated || variant == pdt::Variant::kSegHog;
  const auto mode = config.detector.segmentation.mode == pdt::SegmentationMode::kPaper ? "paper" : "robust";
  const auto assoc = config.tracker.association.mode == pdt::AssociationMode::kPaper ? "paper" : "global";
  std::vector<std::pair<std::string, std::string>> mounts, skipped;
  for (const auto& [k, n] : mounting_used) mounts.emplace_back(k, std::to_string(n));
  for (const auto& [k, n] : summary.skipped) skipped.emplace_back(k, std::to_string(n));
  std::vector<std::pair<std::string, std::string>> corrupt;
  std::size_t corrupt_total = 0;
  for (const auto& [topic, n] : c.corrupt_messages) {
    corrupt.emplace_back(topic, std::to_string(n));
    corrupt_total += n;
  }
  if (corrupt_total > 0) {  // even with --quiet: data was lost
    std::fprintf(stderr, "WARNING: %zu corrupt messages skipped (their arrays claim more than "
                 "their records hold; run.json has them by topic); the first: %s\n",
                 corrupt_total, c.first_corrupt.c_str());
  }
  std::vector<std::pair<std::string, std::string>> floor_json;
  for (const auto& [k, n] : floor_sources) floor_json.emplace_back(k, std::to_string(n));
  floor_json.emplace_back("prior_disagrees", std::to_string(floor_disagreements));
  using pdt::jsonString;
  const std::vector<std::pair<std::string, std::string>> cfg = {
      {"config_dir", jsonString(absolute(opt.config_dir))},
      {"rgb_topic", jsonString(opt.topics.rgb)}, {"depth_topic", jsonString(opt.topics.depth)},
      {"camera_info_topic", jsonString(opt.topics.camera_info)},
      {"odom_topic", jsonString(opt.topics.odom)},
      {"pair_tolerance_ms", num(opt.pair_tolerance_ms)},
      {"stamp_offset_ms", opt.stamp_offset_ms ? num(*opt.stamp_offset_ms) : "null"},
      {"max_stamp_offset_ms", num(opt.max_stamp_offset_ms)},
      {"haar_asynchronous", opt.haar_async ? "true" : "false"},
      {"max_frames", std::to_string(opt.max_frames)},
      {"stride", std::to_string(opt.stride)},
      {"hog_model", jsonString(config.detector.hog.model == pdt::HogModel::kOpenCvDefault ? "opencv_default"
                               : config.detector.hog.model == pdt::HogModel::kFile ? "file" : "both")},
      {"hog_model_path", jsonString(absolute(config.detector.hog.model_path))}};
  const pdt::HaarStats haar = pipeline ? pipeline->haarStats() : pdt::HaarStats{};
  const pdt::HogReuseStats hog = pipeline ? pipeline->hogReuseStats() : pdt::HogReuseStats{};
  const std::vector<std::pair<std::string, std::string>> counts = {
      {"depth_messages", std::to_string(c.depth)}, {"rgb_messages", std::to_string(c.rgb)},
      {"unpaired_depth", std::to_string(c.unpaired_depth)},
      {"unpaired_rgb", std::to_string(c.unpaired_rgb)},
      {"odometry_messages", std::to_string(c.odometry)},
      {"frames_without_odometry", std::to_string(summary.notes.count("no odometry") ? summary.notes.at("no odometry") : 0)},
      {"frames_with_camera_info", std::to_string(camera_info_frames)},
      {"frames_without_depth", std::to_string(summary.notes.count("no valid depth") ? summary.notes.at("no valid depth") : 0)},
      {"late", std::to_string(c.late)},
      {"camera_info_messages", std::to_string(c.camera_info)},
      {"mounting", pdt::jsonObject(mounts, 3)}, {"floor", pdt::jsonObject(floor_json, 3)},
      {"skipped", pdt::jsonObject(skipped, 3)}, {"corrupt_messages", pdt::jsonObject(corrupt, 3)},
      {"haar", pdt::jsonObject({{"cascade_runs", std::to_string(haar.completed)},
                                {"regions_scanned", std::to_string(haar.regions_run)},
                                {"regions_reused", std::to_string(haar.regions_reused)}}, 3)},
      {"hog", pdt::jsonObject({{"windows_scored", std::to_string(hog.windows_scored)},
                               {"windows_reused", std::to_string(hog.windows_reused)}}, 3)}};
  // What was read: the topics used and how they were chosen, the stamp offset.
  const pdt::TopicSelection& sel = input->selection();
  auto topicJson = [](const pdt::SelectedTopic& t) {
    return pdt::jsonObject({{"topic", t.name.empty() ? "null" : jsonString(t.name)},
                            {"how", jsonString(t.how)}}, 4);
  };
  const pdt::StampOffset& so = input->stampOffset();
  const std::vector<std::pair<std::string, std::string>> input_json = {
      {"depth", topicJson(sel.depth)}, {"rgb", topicJson(sel.rgb)},
      {"camera_info", topicJson(sel.camera_info)}, {"odom", topicJson(sel.odom)},
      {"stamp_offset_ms", num(so.offset * 1e3)},
      {"stamp_offset_source", jsonString(input->offsetGiven() ? "given" : "estimated")},
      {"pairs", std::to_string(input->pairs())},
      {"runner_up_offset_ms", std::isfinite(so.runner_up) ? num(so.runner_up * 1e3) : "null"},
      {"runner_up_pairs", std::to_string(so.runner_up_support)}};
  try {
    writer->writeRunJson({{"bag", jsonString(absolute(opt.bag))},
                          {"variant", jsonString(opt.variant)},
                          {"segmentation_mode", segments ? jsonString(mode) : "null"},
                          {"association", jsonString(assoc)},
                          {"frames", std::to_string(index)},
                          {"read_error", read_error.empty() ? "null" : jsonString(read_error)},
                          {"config", pdt::jsonObject(cfg, 2)},
                          {"counts", pdt::jsonObject(counts, 2)},
                          {"input", pdt::jsonObject(input_json, 2)},
                          {"wall_time_s", num(wall)}});
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pdt_offline: %s\n", e.what());
    return 1;
  }
  if (index == 0 && !read_error.empty()) {
    std::fprintf(stderr, "pdt_offline: 0 frames processed: %s is corrupt: %s\n",
                 opt.bag.c_str(), read_error.c_str());
    return kExitCorruptBag;
  }
  if (index == 0) {
    std::size_t skipped_total = 0;
    std::string reasons;
    for (const auto& [k, n] : summary.skipped) {
      skipped_total += n;
      reasons += (reasons.empty() ? "" : ", ") + k + ": " + std::to_string(n);
    }
    std::fprintf(stderr, "pdt_offline: 0 frames processed in %s: %zu depth/rgb pairs at offset "
                 "%+.1f ms, %zu skipped (%s), %zu dropped as late\n", opt.bag.c_str(),
                 input->pairs(), so.offset * 1e3, skipped_total,
                 reasons.empty() ? "-" : reasons.c_str(), c.late);
    return kExitNothingProcessed;
  }
  if (!opt.quiet) {
    std::fprintf(stderr, "%s: variant %s, segmentation %s, association %s -> %s\n",
                 opt.bag.c_str(), opt.variant.c_str(), segments ? mode : "-", assoc,
                 opt.out.c_str());
    std::fprintf(stderr, "input              %zu depth, %zu rgb msgs; %zu unpaired depth, "
                 "%zu unpaired rgb; %zu odometry; camera_info in %zu frames; mounting",
                 c.depth, c.rgb, c.unpaired_depth, c.unpaired_rgb, c.odometry, camera_info_frames);
    for (const auto& [k, n] : mounting_used) std::fprintf(stderr, " %s:%zu", k.c_str(), n);
    std::fprintf(stderr, "\n");
    if (!floor_sources.empty()) {
      std::fprintf(stderr, "floor              ");
      for (const auto& [k, n] : floor_sources) std::fprintf(stderr, " %s:%zu", k.c_str(), n);
      std::fprintf(stderr, " (frames.csv: camera height, pitch, roll per frame)\n");
    }
    summary.print(stderr, wall);
  }
  if (floor_disagreements > 0 && !opt.quiet) {
    std::fprintf(stderr, "WARNING: the floor seen in the depth images disagrees with the mounting "
                 "prior (tf or camera.yaml) in %zu of %llu frames; the floor was used. Last: %s\n",
                 floor_disagreements, static_cast<unsigned long long>(index),
                 last_disagreement.c_str());
  }
  if (summary.notes.count("no valid depth")) {
    std::fprintf(stderr, "WARNING: %zu of %llu frames have no valid depth pixel (all 0, NaN "
                 "or outside depth_metric.yaml's range): nobody can be detected in them\n",
                 summary.notes.at("no valid depth"), static_cast<unsigned long long>(index));
  }
  if (!read_error.empty()) {
    std::fprintf(stderr, "pdt_offline: %s is corrupt part-way: %s; the %llu frames before it "
                 "were processed and written to %s\n", opt.bag.c_str(), read_error.c_str(),
                 static_cast<unsigned long long>(index), opt.out.c_str());
    return kExitPartial;
  }
  return 0;
}
