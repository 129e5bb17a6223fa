// pdt/LatencyBench: a benchmark tool, not a pipeline stage. It stands in for a camera driver
// loaded into pdt's own manager (openni2_camera and freenect_camera are nodelets), so that its
// images reach pdt as shared pointers, without serialisation or a copy between processes. It
// replays a bag's frames at the given rates, restamped with the clock as a driver stamps them,
// and records when /pdt/detections and /pdt/tracks arrive for each stamp.
// scripts/bench_live_latency.py --in-manager loads it and reads the CSV files it writes.
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include <time.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <fstream>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "pdt/DetectedPersonArray.h"
#include "pdt/TrackedPersonArray.h"

namespace pdt {

namespace {

double steadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

double cpuSeconds(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Frame {
  sensor_msgs::Image depth, rgb;
  sensor_msgs::CameraInfo info;
  nav_msgs::Odometry odom;
  bool has_odom = false;
};

struct Topics {
  std::string depth, rgb, info, odom;
};

// The first `n` complete depth / rgb / camera_info sets of the bag, by depth stamp, each with
// the odometry message nearest in time; fewer when the bag holds fewer.
std::vector<Frame> loadFrames(const std::string& path, const Topics& t, size_t n) {
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  rosbag::View view(bag, rosbag::TopicQuery({t.depth, t.rgb, t.info, t.odom}));
  std::map<uint64_t, Frame> by_stamp;
  std::map<uint64_t, int> parts;
  std::vector<nav_msgs::Odometry> odom;
  size_t complete = 0;
  for (const rosbag::MessageInstance& m : view) {
    if (m.getTopic() == t.odom) {
      if (auto o = m.instantiate<nav_msgs::Odometry>()) odom.push_back(*o);
      continue;
    }
    uint64_t s = 0;
    if (auto img = m.instantiate<sensor_msgs::Image>()) {
      s = img->header.stamp.toNSec();
      (m.getTopic() == t.depth ? by_stamp[s].depth : by_stamp[s].rgb) = *img;
    } else if (auto info = m.instantiate<sensor_msgs::CameraInfo>()) {
      s = info->header.stamp.toNSec();
      by_stamp[s].info = *info;
    } else {
      continue;
    }
    if (++parts[s] == 3 && ++complete == n) break;
  }
  std::vector<Frame> out;
  for (auto& [stamp, frame] : by_stamp) {
    if (parts[stamp] != 3 || frame.depth.data.empty() || frame.rgb.data.empty()) continue;
    if (!odom.empty()) {
      const auto nearest = std::min_element(
          odom.begin(), odom.end(), [s = stamp](const auto& a, const auto& b) {
            return std::llabs(static_cast<int64_t>(a.header.stamp.toNSec() - s)) <
                   std::llabs(static_cast<int64_t>(b.header.stamp.toNSec() - s));
          });
      frame.odom = *nearest;
      frame.has_odom = true;
    }
    out.push_back(std::move(frame));
    if (out.size() == n) break;
  }
  if (out.empty()) {
    throw std::runtime_error("no complete depth / rgb / camera_info set on " + t.depth + ", " +
                             t.rgb + ", " + t.info + " in " + path);
  }
  return out;
}

}  // namespace

class LatencyBenchNodelet : public nodelet::Nodelet {
 public:
  ~LatencyBenchNodelet() override {
    stop_ = true;
    if (worker_.joinable()) worker_.join();
  }

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    pnh.param<std::string>("bag", bag_, "");
    pnh.param<std::string>("output", output_, "latency_bench.csv");
    pnh.param("frames", frames_, 300);
    pnh.param("start_delay", start_delay_, 2.0);
    if (!pnh.getParam("rates", rates_)) rates_ = {15.0, 30.0};
    pnh.param<std::string>("depth_topic", topics_.depth,
                           "/mbot06/camera/depth_registered/image_raw");
    pnh.param<std::string>("rgb_topic", topics_.rgb, "/mbot06/camera/rgb/image_raw");
    pnh.param<std::string>("camera_info_topic", topics_.info,
                           "/mbot06/camera/depth_registered/camera_info");
    pnh.param<std::string>("odom_topic", topics_.odom, "/mbot06/odom");
    depth_pub_ = nh.advertise<sensor_msgs::Image>(topics_.depth, 5);
    rgb_pub_ = nh.advertise<sensor_msgs::Image>(topics_.rgb, 5);
    info_pub_ = nh.advertise<sensor_msgs::CameraInfo>(topics_.info, 5);
    odom_pub_ = nh.advertise<nav_msgs::Odometry>(topics_.odom, 20);
    // The graph's two outputs only. Watching the intermediate stages does not time them on
    // one core: the callback that records an arrival waits for the next stage's time slice.
    watch<pdt::DetectedPersonArray>(nh, 0, "/pdt/detections");
    watch<pdt::TrackedPersonArray>(nh, 1, "/pdt/tracks");
    // Its own thread, as a driver's device thread: loading the bag and pacing the frames
    // must not hold one of the manager's worker threads.
    worker_ = std::thread([this] {
      try {
        run();
      } catch (const std::exception& e) {
        NODELET_ERROR("latency bench failed: %s", e.what());
        std::ofstream(output_ + ".error") << e.what() << "\n";
      }
    });
  }

  template <class M>
  void watch(ros::NodeHandle& nh, size_t index, const std::string& topic) {
    subs_.push_back(nh.subscribe<M>(topic, 10, [this, index](const boost::shared_ptr<const M>& m) {
      const double t = steadySeconds();
      std::lock_guard<std::mutex> lock(mutex_);
      arrivals_[index].emplace(m->header.stamp.toNSec(), t);
    }));
  }

  struct RateCpu {
    double rate, wall, process_cpu, source_cpu;
  };

  void run() {
    if (bag_.empty()) throw std::invalid_argument("~bag is not set");
    if (frames_ <= 0 || rates_.empty()) throw std::invalid_argument("~frames or ~rates empty");
    const std::vector<Frame> frames = loadFrames(bag_, topics_, static_cast<size_t>(frames_));
    NODELET_INFO("latency bench: %zu distinct frames from %s, %d per rate", frames.size(),
                 bag_.c_str(), frames_);
    sleepFor(start_delay_);  // the stages' subscriptions connect
    std::vector<RateCpu> cpu;
    for (const double rate : rates_) {
      if (!(rate > 0.0)) throw std::invalid_argument("a rate is not positive");
      const double wall0 = steadySeconds(), proc0 = cpuSeconds(CLOCK_PROCESS_CPUTIME_ID);
      const double src0 = cpuSeconds(CLOCK_THREAD_CPUTIME_ID);
      double next = wall0;
      for (int i = 0; i < frames_ && !stop_; ++i) {
        publishFrame(frames[static_cast<size_t>(i) % frames.size()], rate);
        if ((i + 1) % 50 == 0) NODELET_INFO("latency bench: %.0f Hz, %d/%d", rate, i + 1, frames_);
        next += 1.0 / rate;
        sleepFor(next - steadySeconds());
      }
      sleepFor(1.0);  // the last frames' outputs
      cpu.push_back({rate, steadySeconds() - wall0,
                     cpuSeconds(CLOCK_PROCESS_CPUTIME_ID) - proc0,
                     cpuSeconds(CLOCK_THREAD_CPUTIME_ID) - src0});
    }
    if (!stop_) write(cpu);
  }

  void publishFrame(const Frame& f, double rate) {
    // Fresh messages per frame, as a driver allocates them: a published message is shared
    // with its subscribers and must not change. The copies are made before the stamp.
    auto depth = boost::make_shared<sensor_msgs::Image>(f.depth);
    auto rgb = boost::make_shared<sensor_msgs::Image>(f.rgb);
    auto info = boost::make_shared<sensor_msgs::CameraInfo>(f.info);
    auto odom = boost::make_shared<nav_msgs::Odometry>(f.odom);
    const ros::Time now = ros::Time::now();
    depth->header.stamp = rgb->header.stamp = info->header.stamp = odom->header.stamp = now;
    if (f.has_odom) odom_pub_.publish(odom);
    info_pub_.publish(info);
    rgb_pub_.publish(rgb);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      sent_.push_back({rate, now.toNSec(), steadySeconds()});
    }
    depth_pub_.publish(depth);
  }

  void sleepFor(double seconds) {
    const double until = steadySeconds() + seconds;
    while (!stop_ && steadySeconds() < until) {
      const double left = until - steadySeconds();
      std::this_thread::sleep_for(std::chrono::duration<double>(std::min(left, 0.1)));
    }
  }

  void write(const std::vector<RateCpu>& cpu) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto arrival = [](const std::map<uint64_t, double>& t, uint64_t s) {
      const auto it = t.find(s);
      return it == t.end() ? std::nan("") : it->second;
    };
    // Written under a temporary name and renamed: the script waits for the final name.
    const std::string tmp = output_ + ".tmp";
    {
      std::ofstream f(tmp);
      f.precision(12);
      f << "rate_hz,stamp_ns,sent_s,detections_s,tracks_s\n";
      for (const Sent& s : sent_) {
        f << s.rate << "," << s.stamp << "," << s.at;
        for (const auto& table : arrivals_) f << "," << arrival(table, s.stamp);
        f << "\n";
      }
      std::ofstream c(output_ + ".cpu.csv");
      c << "rate_hz,wall_s,process_cpu_s,source_cpu_s\n";
      for (const RateCpu& r : cpu) {
        c << r.rate << "," << r.wall << "," << r.process_cpu << "," << r.source_cpu << "\n";
      }
      if (!f || !c) throw std::runtime_error("cannot write " + tmp + " or its .cpu.csv");
    }
    if (std::rename(tmp.c_str(), output_.c_str()) != 0) {
      throw std::runtime_error("cannot rename " + tmp + " to " + output_);
    }
    NODELET_INFO("latency bench: written %s", output_.c_str());
  }

  struct Sent {
    double rate;
    uint64_t stamp;
    double at;
  };

  std::string bag_, output_;
  int frames_ = 300;
  double start_delay_ = 2.0;
  std::vector<double> rates_;
  Topics topics_;
  ros::Publisher depth_pub_, rgb_pub_, info_pub_, odom_pub_;
  std::vector<ros::Subscriber> subs_;
  std::mutex mutex_;
  std::vector<Sent> sent_;
  std::array<std::map<uint64_t, double>, 2> arrivals_;  // by watch()'s index
  std::atomic<bool> stop_{false};
  std::thread worker_;
};

}  // namespace pdt

PLUGINLIB_EXPORT_CLASS(pdt::LatencyBenchNodelet, nodelet::Nodelet)
