// What the offline runner reads from a bag, without a master: the odometry (all of it,
// up front, for interpolation at each frame's stamp), the static transforms (camera
// mounting) and the RGB-D frames.
//
// Real bags just work: the topics are the ISR names when present, else found by message
// type and encoding (selectTopics); depth and RGB are paired around the constant stamp
// offset between the two streams estimated from the data (estimateStampOffset, then
// pairStamps), since real drivers stamp the two streams up to ~0.5 s apart; colour images
// in any supported encoding reach the pipeline as bgr8 / rgb8.
#pragma once

#include <rosbag/bag.h>
#include <rosbag/message_instance.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <tf2/buffer_core.h>

#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "pdt/core/odometry_history.h"

namespace pdt {

struct BagTopics {  // ISR defaults (scripts/pdt_synth/bagio.py, launch/pdt.launch)
  std::string rgb = "/mbot06/camera/rgb/image_raw";
  std::string depth = "/mbot06/camera/depth_registered/image_raw";
  std::string camera_info = "/mbot06/camera/depth_registered/camera_info";
  std::string odom = "/mbot06/odom";
  std::string tf_static = "/tf_static";
};

// ---- Pure helpers (no bag; test/gtest/test_bag_input.cpp) -------------------------------

// The constant offset `rgb stamp - depth stamp` of images taken at the same instant.
struct StampOffset {
  bool valid = false;       // false: no rgb stamp within max_offset of any depth stamp
  double offset = 0.0;      // s; the median of the paired differences around the best offset
  std::size_t support = 0;  // depth frames with an rgb within the tolerance of `offset`
  std::size_t depth_frames = 0;  // depth stamps looked at
  // The best offset more than two tolerances away from `offset` and its support: equal
  // support means the stamps cannot tell the two apart (streams of one rate, the offset
  // a multiple of the frame period); the smaller |offset| is chosen then.
  double runner_up = std::numeric_limits<double>::quiet_NaN();
  std::size_t runner_up_support = 0;
};

// The offset within [-max_offset, max_offset] that pairs the most depth stamps with an rgb
// stamp within `tolerance` (ties: the smallest |offset|), refined to the median difference
// of those pairs. Stamps in seconds, any order. Looks at most `max_depth_samples` depth
// stamps, evenly spread.
StampOffset estimateStampOffset(const std::vector<double>& depth, const std::vector<double>& rgb,
                                double tolerance, double max_offset,
                                std::size_t max_depth_samples = 3000);

// Median over the depth stamps of (nearest rgb stamp - depth stamp), without any limit:
// what the streams' offset looks like when nothing pairs. NaN if either is empty.
double medianNearestDifference(const std::vector<double>& depth, const std::vector<double>& rgb);

struct StampPairing {
  // (depth index, rgb index) into the input vectors, in depth stamp order (then index).
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  std::size_t unpaired_depth = 0;
  std::size_t unpaired_rgb = 0;
};

// One-to-one pairs with |rgb - depth - offset| <= tolerance, closest differences first.
StampPairing pairStamps(const std::vector<double>& depth, const std::vector<double>& rgb,
                        double offset, double tolerance);

// A topic of the bag as selectTopics sees it (the first message's fields for images and
// camera_info).
struct BagTopicInfo {
  std::string name;
  std::string type;  // "sensor_msgs/Image", "sensor_msgs/CameraInfo", "nav_msgs/Odometry", ...
  std::size_t messages = 0;
  std::string encoding;  // sensor_msgs/Image only (compressed: of its first message, decoded)
  std::string frame_id;  // Image and CameraInfo
  uint32_t width = 0, height = 0;
  // A sensor_msgs/CompressedImage topic (compressed or compressedDepth): listed with type
  // sensor_msgs/Image, since pdt decodes each message to one (pdt/ros/decompress.h).
  bool compressed = false;
};

struct TopicGiven {  // set on the command line: used as they are, never replaced
  bool rgb = false, depth = false, camera_info = false, odom = false;
};

struct SelectedTopic {
  std::string name;  // empty: none
  std::string how;   // "configured", "by type: ..." or why there is none
};

struct TopicSelection {
  SelectedTopic rgb, depth, camera_info, odom;
  std::vector<std::string> errors;  // a given topic absent or of the wrong type
};

// Per role: the wanted topic if the bag has it with the right type; else (when not given)
// found by type: depth = sensor_msgs/Image in 16UC1 / mono16 / 32FC1 (registered first),
// rgb = a colour sensor_msgs/Image (depth's size first, mono8 last), camera_info = a
// sensor_msgs/CameraInfo of the depth image's size and frame (the depth topic's own first,
// then the rgb topic's), odom = nav_msgs/Odometry.
TopicSelection selectTopics(const std::vector<BagTopicInfo>& topics, const BagTopics& wanted,
                            const TopicGiven& given);

// ---- The bag -----------------------------------------------------------------------------

struct RgbdFrame {
  sensor_msgs::ImageConstPtr depth;
  sensor_msgs::ImageConstPtr rgb;  // bgr8 or rgb8 (other colour encodings converted to bgr8)
  sensor_msgs::CameraInfoConstPtr info;  // latest camera_info seen (else the first); or null
};

struct InputCounts {
  std::size_t depth = 0;           // depth messages in the bag
  std::size_t rgb = 0;             // rgb messages in the bag
  std::size_t unpaired_depth = 0;  // no rgb within the tolerance around the stamp offset
  std::size_t unpaired_rgb = 0;
  std::size_t late = 0;            // paired, but too far out of order in the bag: dropped
  std::size_t odometry = 0;        // odometry messages loaded
  std::size_t static_transforms = 0;
  std::size_t camera_info = 0;     // camera_info messages on the selected topic
  std::map<std::string, std::size_t> skipped;  // frames BagInput could not use, by reason
  // Messages whose arrays claim more than their record holds (bag_message_bounds.h), by
  // topic: skipped, the bag read on (a corrupt image's frame is lost, its partner dropped as
  // late; a corrupt camera_info leaves the previous one in use).
  std::map<std::string, std::size_t> corrupt_messages;
  std::string first_corrupt;  // what was wrong with the first of them
};

struct BagInputOptions {
  BagTopics topics;
  TopicGiven given;
  double pair_tolerance = 0.02;       // s
  std::optional<double> stamp_offset;  // rgb - depth, s; estimated when not set
  double max_stamp_offset = 2.0;       // s, the estimator's search range
};

class BagInput {
 public:
  // Throws std::runtime_error (with rosbag's reason) when the bag cannot be opened or read.
  // Selects the topics, reads every image header and pairs the stamps; a bag without
  // usable depth or rgb is not an error here (see ok() / problem()).
  explicit BagInput(const std::string& path, const BagInputOptions& options);
  BagInput(const std::string& path, const BagTopics& topics, double pair_tolerance);

  // Every odometry message, by header stamp, into `history` (its keep window must be large).
  void loadOdometry(OdometryHistory& history);
  // Loads /tf_static; then target <- source (e.g. base_link <- the image frame), if known.
  void loadStaticTransforms();
  std::optional<Eigen::Isometry3f> staticTransform(const std::string& target,
                                                   const std::string& source) const;

  // Paired frames in depth stamp order; `fn` returns false to stop early. Frames whose rgb
  // cannot be converted are counted in counts().skipped (and reported to `on_skip` once per
  // reason, if given) instead.
  void forEachFrame(const std::function<bool(const RgbdFrame&)>& fn,
                    const std::function<void(const std::string& reason, double stamp)>& on_skip =
                        nullptr);

  const InputCounts& counts() const { return counts_; }
  const BagTopics& topics() const { return topics_; }  // the selected ones ("" = none)
  const TopicSelection& selection() const { return selection_; }
  const std::vector<BagTopicInfo>& bagTopics() const { return bag_topics_; }
  const StampOffset& stampOffset() const { return offset_; }  // estimated (or given)
  bool offsetGiven() const { return offset_given_; }
  double pairTolerance() const { return tolerance_; }
  std::size_t pairs() const { return pairing_.pairs.size(); }
  // Empty when there are frames to process; else why not (no depth topic, no pairs, ...).
  const std::string& problem() const { return problem_; }
  // Set when the bag became unreadable part-way (a corrupt chunk): rosbag's reason and the
  // bag time of the last message read before it. Only the frames before it are paired and
  // processed; the caller reports a partial run.
  const std::string& readError() const { return read_error_; }

 private:
  void selectAndPair(const BagInputOptions& options);
  void noteReadError(const std::exception& e, const ros::Time& last_read);

  rosbag::Bag bag_;
  BagTopics topics_;
  TopicSelection selection_;
  std::vector<BagTopicInfo> bag_topics_;
  std::set<std::string> compressed_topics_;
  // instantiateChecked (bag_message_bounds.h), a corrupt message skipped and counted.
  template <class T>
  boost::shared_ptr<T> readCounted(const rosbag::MessageInstance& m);
  double tolerance_;
  StampOffset offset_;
  bool offset_given_ = false;
  StampPairing pairing_;
  std::vector<double> depth_stamps_, rgb_stamps_;  // view order
  sensor_msgs::CameraInfoConstPtr first_info_;
  std::string problem_;
  std::string read_error_;
  InputCounts counts_;
  tf2::BufferCore tf_;
};

// "none" or the topic's name, for messages.
inline std::string topicOrNone(const std::string& t) { return t.empty() ? "none" : t; }

}  // namespace pdt
