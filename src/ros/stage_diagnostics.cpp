#include "pdt/ros/stage_diagnostics.h"

#include <diagnostic_msgs/DiagnosticStatus.h>

#include <algorithm>
#include <vector>

namespace pdt {

namespace {

constexpr size_t kWindow = 100;

double quantileOf(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

}  // namespace

void StageDiagnostics::init(ros::NodeHandle& nh, ros::NodeHandle& pnh,
                            const std::string& node_name, const std::string& stage, Extra extra) {
  extra_ = std::move(extra);
  updater_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, node_name);
  updater_->setHardwareID("pdt");
  updater_->add(stage, this, &StageDiagnostics::produce);
  // update() itself limits the rate to ~diagnostic_period (default 1 s).
  timer_ = nh.createTimer(ros::Duration(0.5), [this](const ros::TimerEvent&) { updater_->update(); });
}

void StageDiagnostics::frameIn() {
  std::lock_guard<std::mutex> lock(mutex_);
  ++frames_in_;
  last_input_ = ros::Time::now();
}

void StageDiagnostics::processed(double ms) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++processed_;
  times_ms_.push_back(ms);
  if (times_ms_.size() > kWindow) times_ms_.pop_front();
}

void StageDiagnostics::skipped(const std::string& reason) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++skipped_[reason];
  ++skipped_since_report_;
}

void StageDiagnostics::produce(diagnostic_updater::DiagnosticStatusWrapper& s) {
  std::lock_guard<std::mutex> lock(mutex_);
  const ros::Time now = ros::Time::now();
  const double period = last_report_.isZero() ? 0.0 : (now - last_report_).toSec();
  const double rate = period > 0.0 ? (frames_in_ - frames_at_report_) / period : 0.0;
  const std::vector<double> t(times_ms_.begin(), times_ms_.end());
  const double median = quantileOf(t, 0.5), p90 = quantileOf(t, 0.9);
  const double age = last_input_.isZero() ? -1.0 : (now - last_input_).toSec();
  if (frames_in_ == 0) {
    s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no input yet");
  } else if (age > kStaleInput) {
    s.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "no input for %.1f s", age);
  } else if (skipped_since_report_ > 0) {
    s.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "%lu frames skipped since the last report",
               static_cast<unsigned long>(skipped_since_report_));
  } else {
    s.summaryf(diagnostic_msgs::DiagnosticStatus::OK, "%.1f Hz in, median %.2f ms", rate, median);
  }
  s.add("input_rate_hz", rate);
  s.add("frames_in", frames_in_);
  s.add("frames_processed", processed_);
  s.add("processing_median_ms", median);
  s.add("processing_p90_ms", p90);
  s.add("processing_max_ms", t.empty() ? 0.0 : *std::max_element(t.begin(), t.end()));
  for (const auto& [reason, n] : skipped_) s.add("skipped: " + reason, n);
  if (extra_) extra_(s);
  frames_at_report_ = frames_in_;
  skipped_since_report_ = 0;
  last_report_ = now;
}

}  // namespace pdt
