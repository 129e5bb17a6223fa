// Progress bar on stderr and the end-of-run summary of the offline runner.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "run_output.h"

namespace pdt {

class ProgressBar {
 public:
  ProgressBar(std::size_t total, bool enabled) : total_(total), enabled_(enabled) {}
  void update(std::size_t done);  // redraws at most every 0.5 s
  void finish(std::size_t done);

 private:
  void draw(std::size_t done);
  using Clock = std::chrono::steady_clock;
  std::size_t total_;
  bool enabled_;
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_draw_{};
};

// Counters and per-stage times over the run.
struct RunSummary {
  std::size_t frames = 0;
  std::map<std::string, std::size_t> detections_by_layer;
  std::map<std::string, std::size_t> skipped;  // reason -> frames
  std::map<std::string, std::size_t> notes;    // other counters (odometry missing, ...)
  std::set<unsigned> ids_used, ids_confirmed;
  std::map<std::string, std::vector<double>> stage_ms;  // stage -> one value per frame

  void addFrame(const FrameRecord& rec, const DetectedPersonArray& dets,
                const std::vector<Track>& tracks);
  void print(std::FILE* out, double wall_s) const;
};

double median(std::vector<double> v);
double percentile(std::vector<double> v, double q);

}  // namespace pdt
