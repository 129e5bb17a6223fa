#include "bag_input.h"

#include <cv_bridge/cv_bridge.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/view.h>
#include <ros/serialization.h>
#include <std_msgs/Header.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "bag_file_check.h"
#include "bag_message_bounds.h"
#include "pdt/core/depth_image.h"
#include "pdt/ros/decompress.h"
#include "pdt/ros/ros_conversions.h"
#include "pdt/ros/tracker_msgs.h"

// The leading fields of sensor_msgs/Image, read without copying the pixels: rosbag accepts
// any type whose MD5Sum is "*", and deserialisation stops after the fields read.
namespace pdt {
namespace bag_peek {
struct ImageHead {
  std_msgs::Header header;
  uint32_t height = 0;
  uint32_t width = 0;
  std::string encoding;
};
}  // namespace bag_peek
}  // namespace pdt

namespace ros {
namespace message_traits {
template <>
struct MD5Sum<pdt::bag_peek::ImageHead> {
  static const char* value() { return "*"; }
  static const char* value(const pdt::bag_peek::ImageHead&) { return value(); }
};
template <>
struct DataType<pdt::bag_peek::ImageHead> {
  static const char* value() { return "*"; }
  static const char* value(const pdt::bag_peek::ImageHead&) { return value(); }
};
template <>
struct Definition<pdt::bag_peek::ImageHead> {
  static const char* value() { return ""; }
  static const char* value(const pdt::bag_peek::ImageHead&) { return value(); }
};
}  // namespace message_traits
namespace serialization {
template <>
struct Serializer<pdt::bag_peek::ImageHead> {
  template <typename Stream>
  inline static void read(Stream& stream, pdt::bag_peek::ImageHead& m) {
    stream.next(m.header);
    stream.next(m.height);
    stream.next(m.width);
    stream.next(m.encoding);
  }
};
}  // namespace serialization
}  // namespace ros

namespace pdt {

namespace {

constexpr char kImage[] = "sensor_msgs/Image";
constexpr char kCompressedImage[] = "sensor_msgs/CompressedImage";
constexpr char kCameraInfo[] = "sensor_msgs/CameraInfo";
constexpr char kOdometry[] = "nav_msgs/Odometry";
constexpr double kEps = 1e-9;  // s, stamps compared at the tolerance's edge

// Messages held while waiting for a pair's partner before the pair is dropped as late.
constexpr std::size_t kMaxBuffered = 120;

// ---- Offset estimation and pairing ---------------------------------------------------------

struct Diff {
  double v;            // rgb - depth
  std::uint32_t depth;  // index into the sampled depth stamps
};

// Distinct depth frames with a difference in [v_k - tol, v_k + tol], for every k (sorted).
std::vector<std::size_t> windowSupport(const std::vector<Diff>& diffs, std::size_t n_depth,
                                       double tol) {
  std::vector<std::size_t> support(diffs.size());
  std::vector<std::uint32_t> count(n_depth, 0);
  std::size_t distinct = 0, lo = 0, hi = 0;
  for (std::size_t k = 0; k < diffs.size(); ++k) {
    while (hi < diffs.size() && diffs[hi].v <= diffs[k].v + tol + kEps) {
      if (count[diffs[hi].depth]++ == 0) ++distinct;
      ++hi;
    }
    while (diffs[lo].v < diffs[k].v - tol - kEps) {
      if (--count[diffs[lo].depth] == 0) --distinct;
      ++lo;
    }
    support[k] = distinct;
  }
  return support;
}

// Median of, per depth frame, the difference closest to `center` within the tolerance.
double refine(const std::vector<Diff>& diffs, std::size_t n_depth, double center, double tol) {
  std::vector<double> best(n_depth, std::numeric_limits<double>::quiet_NaN());
  const auto first = std::lower_bound(diffs.begin(), diffs.end(), center - tol - kEps,
                                      [](const Diff& d, double v) { return d.v < v; });
  for (auto it = first; it != diffs.end() && it->v <= center + tol + kEps; ++it) {
    double& b = best[it->depth];
    if (std::isnan(b) || std::abs(it->v - center) < std::abs(b - center)) b = it->v;
  }
  std::vector<double> v;
  for (double b : best) {
    if (!std::isnan(b)) v.push_back(b);
  }
  if (v.empty()) return center;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

// The index of the best center (most support, then smallest |v|) among those `allowed`.
template <typename Pred>
std::optional<std::size_t> bestCenter(const std::vector<Diff>& diffs,
                                      const std::vector<std::size_t>& support, Pred allowed) {
  std::optional<std::size_t> best;
  for (std::size_t k = 0; k < diffs.size(); ++k) {
    if (!allowed(diffs[k].v)) continue;
    if (!best || support[k] > support[*best] ||
        (support[k] == support[*best] && std::abs(diffs[k].v) < std::abs(diffs[*best].v))) {
      best = k;
    }
  }
  return best;
}

}  // namespace

StampOffset estimateStampOffset(const std::vector<double>& depth, const std::vector<double>& rgb,
                                double tolerance, double max_offset,
                                std::size_t max_depth_samples) {
  StampOffset r;
  if (depth.empty() || rgb.empty()) return r;
  std::vector<double> d = depth, g = rgb;
  std::sort(d.begin(), d.end());
  std::sort(g.begin(), g.end());
  std::vector<double> ds;
  const std::size_t n = std::max<std::size_t>(1, std::min(max_depth_samples, d.size()));
  for (std::size_t k = 0; k < n; ++k) ds.push_back(d[k * d.size() / n]);
  r.depth_frames = ds.size();

  std::vector<Diff> diffs;
  for (std::size_t i = 0; i < ds.size(); ++i) {
    auto it = std::lower_bound(g.begin(), g.end(), ds[i] - max_offset - kEps);
    for (; it != g.end() && *it <= ds[i] + max_offset + kEps; ++it) {
      diffs.push_back({*it - ds[i], static_cast<std::uint32_t>(i)});
    }
  }
  if (diffs.empty()) return r;
  std::sort(diffs.begin(), diffs.end(), [](const Diff& a, const Diff& b) {
    return a.v < b.v || (a.v == b.v && a.depth < b.depth);
  });
  const std::vector<std::size_t> support = windowSupport(diffs, ds.size(), tolerance);
  const std::size_t best = *bestCenter(diffs, support, [](double) { return true; });
  double offset = diffs[best].v;
  for (int iter = 0; iter < 3; ++iter) offset = refine(diffs, ds.size(), offset, tolerance);
  r.valid = true;
  r.offset = offset;
  r.support = pairStamps(ds, g, offset, tolerance).pairs.size();

  const auto other = bestCenter(diffs, support, [&](double v) {
    return std::abs(v - offset) > 2.0 * tolerance + kEps;
  });
  if (other) {
    const double o = refine(diffs, ds.size(), diffs[*other].v, tolerance);
    r.runner_up = o;
    r.runner_up_support = pairStamps(ds, g, o, tolerance).pairs.size();
  }
  return r;
}

double medianNearestDifference(const std::vector<double>& depth, const std::vector<double>& rgb) {
  if (depth.empty() || rgb.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::vector<double> g = rgb;
  std::sort(g.begin(), g.end());
  std::vector<double> d;
  for (double t : depth) {
    const auto it = std::lower_bound(g.begin(), g.end(), t);
    double best = std::numeric_limits<double>::infinity();
    if (it != g.end()) best = *it - t;
    if (it != g.begin() && t - *(it - 1) < std::abs(best)) best = *(it - 1) - t;
    d.push_back(best);
  }
  std::sort(d.begin(), d.end());
  const std::size_t m = d.size() / 2;
  return d.size() % 2 ? d[m] : 0.5 * (d[m - 1] + d[m]);
}

StampPairing pairStamps(const std::vector<double>& depth, const std::vector<double>& rgb,
                        double offset, double tolerance) {
  StampPairing out;
  std::vector<std::size_t> order(rgb.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return rgb[a] < rgb[b]; });
  struct Candidate {
    double dt;
    std::size_t i, j;
  };
  std::vector<Candidate> cand;
  for (std::size_t i = 0; i < depth.size(); ++i) {
    const double target = depth[i] + offset;
    auto it = std::lower_bound(order.begin(), order.end(), target - tolerance - kEps,
                               [&](std::size_t j, double v) { return rgb[j] < v; });
    for (; it != order.end() && rgb[*it] <= target + tolerance + kEps; ++it) {
      cand.push_back({std::abs(rgb[*it] - target), i, *it});
    }
  }
  std::sort(cand.begin(), cand.end(), [](const Candidate& a, const Candidate& b) {
    return std::tie(a.dt, a.i, a.j) < std::tie(b.dt, b.i, b.j);
  });
  std::vector<char> depth_used(depth.size(), 0), rgb_used(rgb.size(), 0);
  for (const Candidate& c : cand) {
    if (depth_used[c.i] || rgb_used[c.j]) continue;
    depth_used[c.i] = rgb_used[c.j] = 1;
    out.pairs.emplace_back(c.i, c.j);
  }
  std::sort(out.pairs.begin(), out.pairs.end(), [&](const auto& a, const auto& b) {
    return depth[a.first] < depth[b.first] ||
           (depth[a.first] == depth[b.first] && a.first < b.first);
  });
  out.unpaired_depth = depth.size() - out.pairs.size();
  out.unpaired_rgb = rgb.size() - out.pairs.size();
  return out;
}

// ---- Topic selection -------------------------------------------------------------------------

namespace {

const BagTopicInfo* findTopic(const std::vector<BagTopicInfo>& ts, const std::string& name) {
  for (const BagTopicInfo& t : ts) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

bool contains(const std::string& s, const char* w) { return s.find(w) != std::string::npos; }

std::string parentOf(const std::string& topic) {
  const auto p = topic.rfind('/');
  return p == std::string::npos ? std::string() : topic.substr(0, p);
}

std::string sizeOf(const BagTopicInfo& t) {
  return std::to_string(t.width) + "x" + std::to_string(t.height);
}

// The candidate with the largest key (then the first name); "others" lists the rest.
template <typename Key>
const BagTopicInfo* pick(const std::vector<const BagTopicInfo*>& cands, Key key,
                         std::string& others) {
  const BagTopicInfo* best = nullptr;
  for (const BagTopicInfo* c : cands) {
    if (!best || key(*c) > key(*best) || (key(*c) == key(*best) && c->name < best->name)) best = c;
  }
  for (const BagTopicInfo* c : cands) {
    if (c != best) others += (others.empty() ? "" : ", ") + c->name;
  }
  return best;
}

std::string withOthers(std::string how, const std::string& others) {
  return others.empty() ? how : how + "; also: " + others;
}

// The encoding, frame and size of a topic, from its first message.
void surveyMessage(const rosbag::MessageInstance& m, const std::string& type, BagTopicInfo& t,
                   std::set<std::string>& compressed_topics) {
  if (type == kCompressedImage) {
    t.type = kImage;
    t.compressed = true;
    compressed_topics.insert(t.name);
    if (auto c = instantiateChecked<sensor_msgs::CompressedImage>(m)) {
      t.frame_id = c->header.frame_id;
      try {
        const sensor_msgs::ImagePtr img = decompress(*c);
        t.encoding = img->encoding;
        t.width = img->width;
        t.height = img->height;
      } catch (const std::exception& e) {
        t.encoding = "(does not decode: " + std::string(e.what()) + ")";
      }
    }
  } else if (type == kImage) {
    if (auto h = m.instantiate<bag_peek::ImageHead>()) {
      t.encoding = h->encoding;
      t.frame_id = h->header.frame_id;
      t.width = h->width;
      t.height = h->height;
    }
  } else if (type == kCameraInfo) {
    if (auto ci = instantiateChecked<sensor_msgs::CameraInfo>(m)) {
      t.frame_id = ci->header.frame_id;
      t.width = ci->width;
      t.height = ci->height;
    }
  }
}

}  // namespace

TopicSelection selectTopics(const std::vector<BagTopicInfo>& ts, const BagTopics& wanted,
                            const TopicGiven& given) {
  TopicSelection s;
  // The wanted topic when the bag has it with the right type. A given topic is never
  // replaced: absent or mistyped is an error.
  auto configured = [&](const char* role, const std::string& want, const char* type,
                        bool is_given, SelectedTopic& out) {
    const BagTopicInfo* t = want.empty() ? nullptr : findTopic(ts, want);
    if (t && t->type == type) {
      out = {want, "configured"};
      return true;
    }
    if (!is_given) return false;
    const std::string why = t ? want + " is " + t->type + ", not " + type
                              : want + " is not in the bag";
    s.errors.push_back(std::string(role) + " topic " + why);
    out = {"", "given topic " + why};
    return true;
  };
  // "; /topic is T, not U" when the wanted topic is in the bag with another type (a bag
  // whose image topics carry something else), so the user sees why it was not taken.
  auto mistyped = [&](const std::string& want, const char* type) {
    const BagTopicInfo* t = want.empty() ? nullptr : findTopic(ts, want);
    return t && t->type != type ? "; " + want + " is " + t->type + ", not " + type
                                : std::string();
  };
  auto ofType = [&](const char* type) {
    std::vector<const BagTopicInfo*> v;
    for (const BagTopicInfo& t : ts) {
      if (t.type == type) v.push_back(&t);
    }
    return v;
  };

  if (!configured("depth", wanted.depth, kImage, given.depth, s.depth)) {
    std::vector<const BagTopicInfo*> cands;
    for (const BagTopicInfo* t : ofType(kImage)) {
      if (depthEncodingFromString(t->encoding)) cands.push_back(t);
    }
    std::string others;
    const BagTopicInfo* b = pick(cands, [](const BagTopicInfo& t) {
      return std::make_tuple(contains(t.name, "registered"), contains(t.name, "depth"),
                             t.messages);
    }, others);
    s.depth = b ? SelectedTopic{b->name, withOthers("by type: " + std::string(kImage) + " " +
                                                        b->encoding + " " + sizeOf(*b), others)}
                : SelectedTopic{"", "no " + std::string(kImage) +
                                        " topic in 16UC1 / mono16 / 32FC1 in the bag" +
                                        mistyped(wanted.depth, kImage)};
  }
  const BagTopicInfo* depth = findTopic(ts, s.depth.name);

  if (!configured("rgb", wanted.rgb, kImage, given.rgb, s.rgb)) {
    std::vector<const BagTopicInfo*> cands;
    for (const BagTopicInfo* t : ofType(kImage)) {
      if (t->name != s.depth.name && isSupportedColourEncoding(t->encoding)) cands.push_back(t);
    }
    std::string others;
    const BagTopicInfo* b = pick(cands, [&](const BagTopicInfo& t) {
      const bool same_size = depth && t.width == depth->width && t.height == depth->height;
      return std::make_tuple(same_size, t.encoding != "mono8",
                             contains(t.name, "rgb") || contains(t.name, "color"), t.messages);
    }, others);
    s.rgb = b ? SelectedTopic{b->name, withOthers("by type: " + std::string(kImage) + " " +
                                                      b->encoding + " " + sizeOf(*b), others)}
              : SelectedTopic{"", "no colour " + std::string(kImage) +
                                      " topic (rgb8, bgr8, mono8, bayer_*8) in the bag" +
                                      mistyped(wanted.rgb, kImage)};
  }

  if (!configured("camera_info", wanted.camera_info, kCameraInfo, given.camera_info,
                  s.camera_info)) {
    std::vector<const BagTopicInfo*> cands;
    for (const BagTopicInfo* t : ofType(kCameraInfo)) {
      if (!depth) break;
      const bool same_size = t->width == depth->width && t->height == depth->height;
      // Another resolution of the same frame is fine (K is scaled), if the aspect matches.
      const bool same_aspect = t->width > 0 && t->height > 0 &&
                               std::uint64_t{t->width} * depth->height ==
                                   std::uint64_t{t->height} * depth->width;
      const bool same_frame = !t->frame_id.empty() && t->frame_id == depth->frame_id;
      const bool sibling = parentOf(t->name) == parentOf(s.depth.name) ||
                           parentOf(t->name) == parentOf(s.rgb.name);
      if ((same_frame && same_aspect) || (same_size && sibling)) cands.push_back(t);
    }
    std::string others;
    const BagTopicInfo* b = pick(cands, [&](const BagTopicInfo& t) {
      return std::make_tuple(!t.frame_id.empty() && t.frame_id == depth->frame_id,
                             parentOf(t.name) == parentOf(s.depth.name),
                             parentOf(t.name) == parentOf(s.rgb.name),
                             t.width == depth->width && t.height == depth->height, t.messages);
    }, others);
    if (b) {
      std::string how = "by type: " + std::string(kCameraInfo) + " " + sizeOf(*b) + " in " +
                        (b->frame_id.empty() ? "no frame" : b->frame_id);
      if (parentOf(b->name) == parentOf(s.depth.name)) {
        how += ", the depth topic's";
      } else if (parentOf(b->name) == parentOf(s.rgb.name)) {
        how += ", the rgb topic's";
      }
      s.camera_info = {b->name, withOthers(how, others)};
    } else {
      s.camera_info = {"", "no " + std::string(kCameraInfo) +
                               " matching the depth image's frame and size in the bag"};
    }
  }

  if (!configured("odom", wanted.odom, kOdometry, given.odom, s.odom)) {
    std::string others;
    const BagTopicInfo* b = pick(ofType(kOdometry), [](const BagTopicInfo& t) {
      return std::make_tuple(contains(t.name, "odom"), t.messages);
    }, others);
    s.odom = b ? SelectedTopic{b->name, withOthers("by type: " + std::string(kOdometry), others)}
               : SelectedTopic{"", "no " + std::string(kOdometry) + " in the bag"};
  }
  return s;
}

// ---- BagInput --------------------------------------------------------------------------------

template <class T>
boost::shared_ptr<T> BagInput::readCounted(const rosbag::MessageInstance& m) {
  try {
    return instantiateChecked<T>(m);
  } catch (const CorruptMessage& e) {
    if (counts_.corrupt_messages[m.getTopic()]++ == 0 && counts_.first_corrupt.empty()) {
      counts_.first_corrupt = e.what();
    }
    return nullptr;
  }
}

BagInput::BagInput(const std::string& path, const BagTopics& topics, double pair_tolerance)
    : BagInput(path, [&] {
        BagInputOptions o;
        o.topics = topics;
        o.pair_tolerance = pair_tolerance;
        return o;
      }()) {}

BagInput::BagInput(const std::string& path, const BagInputOptions& options)
    : topics_(options.topics), tolerance_(options.pair_tolerance), tf_(ros::Duration(1e6)) {
  if (const std::string why = diagnoseUnopenableBag(path); !why.empty()) {
    throw std::runtime_error("cannot open bag " + path + ": " + why);
  }
  if (const std::string why = checkBagRecords(path); !why.empty()) {
    throw std::runtime_error("cannot open bag " + path + ": " + why +
                             "; `rosbag reindex " + path + "` may recover the chunks before it");
  }
  try {
    bag_.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    const std::string why = diagnoseUnopenableBag(path);
    throw std::runtime_error("cannot open bag " + path + ": " + e.what() +
                             (why.empty() ? "" : " (" + why + ")"));
  }
  try {
    selectAndPair(options);
  } catch (const ros::Exception& e) {  // rosbag's and the deserialiser's errors
    throw std::runtime_error("cannot read bag " + path + ": " + e.what());
  }
}

void BagInput::selectAndPair(const BagInputOptions& options) {
  // Every topic with its type, message count and (images, camera_info) first message.
  std::map<std::string, std::string> types;
  rosbag::View all(bag_);
  for (const rosbag::ConnectionInfo* c : all.getConnections()) types.emplace(c->topic, c->datatype);
  for (const auto& [name, type] : types) {
    BagTopicInfo t;
    t.name = name;
    t.type = type;
    rosbag::View view(bag_, rosbag::TopicQuery(name));
    t.messages = view.size();
    for (const rosbag::MessageInstance& m : view) {
      try {
        surveyMessage(m, type, t, compressed_topics_);
      } catch (const CorruptMessage&) {
        // counted when the frames are read
      }
      break;
    }
    bag_topics_.push_back(std::move(t));
  }

  selection_ = selectTopics(bag_topics_, options.topics, options.given);
  topics_.rgb = selection_.rgb.name;
  topics_.depth = selection_.depth.name;
  topics_.camera_info = selection_.camera_info.name;
  topics_.odom = selection_.odom.name;
  if (!selection_.errors.empty()) {
    problem_ = selection_.errors.front();
    return;
  }
  if (topics_.depth.empty()) {
    problem_ = "no depth topic: " + selection_.depth.how;
    return;
  }
  if (topics_.rgb.empty()) {
    problem_ = "no rgb topic: " + selection_.rgb.how;
    return;
  }
  if (topics_.rgb == topics_.depth) {
    problem_ = "rgb and depth topic are both " + topics_.rgb;
    return;
  }

  // Every image stamp, in the order forEachFrame's view returns the messages.
  std::vector<std::string> query{topics_.depth, topics_.rgb};
  if (!topics_.camera_info.empty()) query.push_back(topics_.camera_info);
  ros::Time last_read;
  try {
    for (const rosbag::MessageInstance& m : rosbag::View(bag_, rosbag::TopicQuery(query))) {
      last_read = m.getTime();
      if (m.getTopic() == topics_.camera_info) {
        ++counts_.camera_info;
        try {
          if (!first_info_) first_info_ = instantiateChecked<sensor_msgs::CameraInfo>(m);
        } catch (const CorruptMessage&) {
          // counted when forEachFrame reads it
        }
        continue;
      }
      double stamp = std::numeric_limits<double>::quiet_NaN();
      if (compressed_topics_.count(m.getTopic())) {
        if (const auto c = instantiateChecked<sensor_msgs::CompressedImage>(m)) {
          stamp = c->header.stamp.toSec();
        }
      } else if (const auto h = m.instantiate<bag_peek::ImageHead>()) {
        stamp = h->header.stamp.toSec();
      }
      (m.getTopic() == topics_.depth ? depth_stamps_ : rgb_stamps_).push_back(stamp);
    }
  } catch (const ros::Exception& e) {  // a corrupt chunk: keep the images before it
    noteReadError(e, last_read);
  }
  counts_.depth = depth_stamps_.size();
  counts_.rgb = rgb_stamps_.size();
  if (depth_stamps_.empty() || rgb_stamps_.empty()) {
    problem_ = depth_stamps_.empty() ? "no messages on the depth topic " + topics_.depth
                                     : "no messages on the rgb topic " + topics_.rgb;
    if (!read_error_.empty()) problem_ += " before the bag's first corrupt chunk: " + read_error_;
    return;
  }

  if (options.stamp_offset) {
    offset_given_ = true;
    offset_.valid = true;
    offset_.offset = *options.stamp_offset;
  } else {
    offset_ = estimateStampOffset(depth_stamps_, rgb_stamps_, tolerance_,
                                  options.max_stamp_offset);
  }
  if (offset_.valid) pairing_ = pairStamps(depth_stamps_, rgb_stamps_, offset_.offset, tolerance_);
  counts_.unpaired_depth = depth_stamps_.size() - pairing_.pairs.size();
  counts_.unpaired_rgb = rgb_stamps_.size() - pairing_.pairs.size();
  if (pairing_.pairs.empty()) {
    const auto [d0, d1] = std::minmax_element(depth_stamps_.begin(), depth_stamps_.end());
    const auto [r0, r1] = std::minmax_element(rgb_stamps_.begin(), rgb_stamps_.end());
    char buf[320];
    std::snprintf(buf, sizeof(buf),
                  "; the nearest rgb stamp is %+.1f ms from a depth stamp (median); depth stamps "
                  "%.3f-%.3f s, rgb %.3f-%.3f s",
                  medianNearestDifference(depth_stamps_, rgb_stamps_) * 1e3, *d0, *d1, *r0, *r1);
    char o[160];
    if (!offset_.valid) {
      std::snprintf(o, sizeof(o), "no depth/rgb pairs: no rgb stamp within %.0f ms of any depth "
                    "stamp (--max-stamp-offset)", options.max_stamp_offset * 1e3);
    } else {
      std::snprintf(o, sizeof(o), "no depth/rgb pairs within %.0f ms around the %s stamp offset "
                    "%+.1f ms", tolerance_ * 1e3, offset_given_ ? "given" : "estimated",
                    offset_.offset * 1e3);
    }
    problem_ = std::string(o) + buf;
  }
}

void BagInput::loadOdometry(OdometryHistory& history) {
  if (topics_.odom.empty()) return;
  struct Sample {
    double t;
    Pose2D pose;
    Twist2D twist;
  };
  std::vector<Sample> poses;
  ros::Time last_read;
  try {
    for (const rosbag::MessageInstance& m :
         rosbag::View(bag_, rosbag::TopicQuery(topics_.odom))) {
      last_read = m.getTime();
      const auto odom = m.instantiate<nav_msgs::Odometry>();
      if (!odom) continue;
      const auto& p = odom->pose.pose;
      const auto& v = odom->twist.twist;
      poses.push_back({odom->header.stamp.toSec(),
                       Pose2D{p.position.x, p.position.y, tracker_msgs::yawOf(p.orientation)},
                       Twist2D{v.linear.x, v.linear.y, v.angular.z}});
    }
  } catch (const ros::Exception& e) {  // the poses before a corrupt chunk still serve
    noteReadError(e, last_read);
  }
  std::stable_sort(poses.begin(), poses.end(),
                   [](const Sample& a, const Sample& b) { return a.t < b.t; });
  for (const Sample& s : poses) counts_.odometry += history.add(s.t, s.pose, s.twist) ? 1 : 0;
}

void BagInput::loadStaticTransforms() {
  ros::Time last_read;
  try {
    for (const rosbag::MessageInstance& m :
         rosbag::View(bag_, rosbag::TopicQuery(topics_.tf_static))) {
      last_read = m.getTime();
      const auto tf = readCounted<tf2_msgs::TFMessage>(m);
      if (!tf) continue;
      for (const geometry_msgs::TransformStamped& t : tf->transforms) {
        if (tf_.setTransform(t, "bag", true)) ++counts_.static_transforms;
      }
    }
  } catch (const ros::Exception& e) {
    noteReadError(e, last_read);
  }
}

std::optional<Eigen::Isometry3f> BagInput::staticTransform(const std::string& target,
                                                           const std::string& source) const {
  try {
    return tf2::transformToEigen(tf_.lookupTransform(target, source, ros::Time(0))).cast<float>();
  } catch (const tf2::TransformException&) {
    return std::nullopt;
  }
}

void BagInput::forEachFrame(
    const std::function<bool(const RgbdFrame&)>& fn,
    const std::function<void(const std::string& reason, double stamp)>& on_skip) {
  const std::vector<std::pair<std::size_t, std::size_t>>& pairs = pairing_.pairs;
  if (pairs.empty()) return;
  constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  std::vector<std::size_t> depth_pair(depth_stamps_.size(), kNone);
  std::vector<std::size_t> rgb_pair(rgb_stamps_.size(), kNone);
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    depth_pair[pairs[p].first] = p;
    rgb_pair[pairs[p].second] = p;
  }
  std::map<std::size_t, sensor_msgs::ImageConstPtr> depth_got, rgb_got;  // by pair
  std::size_t next = 0;  // pairs before it are emitted or dropped
  sensor_msgs::CameraInfoConstPtr info = first_info_;

  // Emits the pairs in order while both images are here; at the end or with too many
  // images held, an incomplete head pair is dropped as late.
  auto emit = [&](bool end) {
    while (next < pairs.size()) {
      const auto d = depth_got.find(next), r = rgb_got.find(next);
      if (d == depth_got.end() || r == rgb_got.end()) {
        if (!end && depth_got.size() + rgb_got.size() <= kMaxBuffered) return true;
        ++counts_.late;
        if (d != depth_got.end()) depth_got.erase(d);
        if (r != rgb_got.end()) rgb_got.erase(r);
        ++next;
        continue;
      }
      RgbdFrame frame{d->second, r->second, info};
      depth_got.erase(d);
      rgb_got.erase(r);
      ++next;
      const std::string& e = frame.rgb->encoding;
      if (e != "bgr8" && e != "rgb8") {
        try {
          frame.rgb = toBgr8(frame.rgb)->toImageMsg();
        } catch (const std::invalid_argument& ex) {
          const std::string reason = isSupportedColourEncoding(e)
                                         ? "corrupt rgb image"
                                         : "rgb encoding '" + e + "'";
          if (counts_.skipped[reason]++ == 0 && on_skip) {
            on_skip(ex.what(), frame.depth->header.stamp.toSec());
          }
          continue;
        }
      }
      if (!fn(frame)) return false;
    }
    return true;
  };

  std::vector<std::string> query{topics_.depth, topics_.rgb};
  if (!topics_.camera_info.empty()) query.push_back(topics_.camera_info);
  std::size_t di = 0, ri = 0;
  ros::Time last_read;
  try {
    for (const rosbag::MessageInstance& m : rosbag::View(bag_, rosbag::TopicQuery(query))) {
      last_read = m.getTime();
      if (m.getTopic() == topics_.camera_info) {
        if (auto ci = readCounted<sensor_msgs::CameraInfo>(m)) info = ci;
        continue;
      }
      const bool is_depth = m.getTopic() == topics_.depth;
      const std::size_t k = is_depth ? di++ : ri++;
      const std::vector<std::size_t>& index = is_depth ? depth_pair : rgb_pair;
      if (k >= index.size() || index[k] == kNone || index[k] < next) continue;
      sensor_msgs::ImageConstPtr img;
      if (compressed_topics_.count(m.getTopic())) {
        // A frame that does not decode is counted, and its partner waits out as late.
        if (const auto c = readCounted<sensor_msgs::CompressedImage>(m)) {
          try {
            img = decompress(*c);
          } catch (const std::exception&) {
            ++counts_.skipped["compressed image does not decode"];
          }
        }
      } else {
        img = readCounted<sensor_msgs::Image>(m);
      }
      if (img) (is_depth ? depth_got : rgb_got)[index[k]] = img;
      if (!emit(false)) return;
    }
  } catch (const ros::Exception& e) {  // a chunk the stamp scan read but that fails now
    noteReadError(e, last_read);
  }
  emit(true);
}

void BagInput::noteReadError(const std::exception& e, const ros::Time& last_read) {
  if (!read_error_.empty()) return;
  char at[64];
  std::snprintf(at, sizeof(at), "%.3f", last_read.toSec());
  read_error_ = std::string(e.what()) + " (after bag time " + at + " s)";
}

}  // namespace pdt
