// One /diagnostics status per pipeline stage (diagnostic_updater, 1 Hz): input rate,
// processing time (median, p90, max over the last 100 frames), frames skipped by reason,
// and whatever the stage adds (the floor estimate, the Haar queue, the tracks). rqt's
// robot monitor and a robot's diagnostic_aggregator read it.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>

#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace pdt {

class StageDiagnostics {
 public:
  using Extra = std::function<void(diagnostic_updater::DiagnosticStatusWrapper&)>;

  // `stage`: the status name's suffix ("segmentation"); `extra` adds the stage's own keys
  // (called from the updater's timer, so it must lock what it reads).
  void init(ros::NodeHandle& nh, ros::NodeHandle& pnh, const std::string& node_name,
            const std::string& stage, Extra extra = {});

  // Counts and times one frame: `process` runs and its time is recorded; an exception it
  // throws counts the frame as skipped under `reason` and is rethrown for the caller to log.
  template <typename Fn>
  void frame(const char* reason, Fn&& process) {
    frameIn();
    const auto t0 = std::chrono::steady_clock::now();
    try {
      process();
    } catch (...) {
      skipped(reason);
      throw;
    }
    processed(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                  .count());
  }

  void frameIn();                            // a message (or synchronised set) arrived
  void processed(double ms);                 // one frame's processing time
  void skipped(const std::string& reason);   // a frame dropped, with why

  // Without input for this long the status goes to WARN, seconds (default 2).
  static constexpr double kStaleInput = 2.0;

 private:
  void produce(diagnostic_updater::DiagnosticStatusWrapper& status);

  std::unique_ptr<diagnostic_updater::Updater> updater_;
  ros::Timer timer_;
  Extra extra_;
  std::mutex mutex_;
  std::deque<double> times_ms_;
  std::map<std::string, uint64_t> skipped_;
  uint64_t frames_in_ = 0, processed_ = 0, skipped_since_report_ = 0;
  uint64_t frames_at_report_ = 0;
  ros::Time last_input_, last_report_;
};

}  // namespace pdt
