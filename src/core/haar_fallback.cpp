#include "pdt/core/haar_fallback.h"

#include <opencv2/imgproc.hpp>
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <memory>
#include <stdexcept>

namespace pdt {

HaarRequest makeHaarRequest(uint64_t frame_id, const cv::Mat& bgr,
                            const std::vector<cv::Rect>& regions, double stamp) {
  HaarRequest request;
  request.frame_id = frame_id;
  request.stamp = stamp;
  const cv::Rect bounds(0, 0, bgr.cols, bgr.rows);
  for (const cv::Rect& r : regions) {
    const cv::Rect clipped = r & bounds;
    if (clipped.empty()) continue;
    HaarRegion region;
    region.rect = clipped;
    if (bgr.channels() == 3) {
      cv::cvtColor(bgr(clipped), region.gray, cv::COLOR_BGR2GRAY);
    } else {
      region.gray = bgr(clipped).clone();
    }
    request.regions.push_back(std::move(region));
  }
  return request;
}

HaarCascadeDetector::HaarCascadeDetector(const HaarParams& params) : params_(params) {
  bool loaded = false;
  try {
    loaded = cascade_.load(params_.cascade_path);
  } catch (const cv::Exception&) {
    loaded = false;
  }
  if (!loaded) {
    throw std::runtime_error("Haar cascade '" + params_.cascade_path +
                             "' cannot be loaded (missing? on Debian it comes with the "
                             "opencv-data package)");
  }
}

std::vector<HaarDetection> HaarCascadeDetector::detect(const HaarRequest& request) {
  std::vector<HaarDetection> out;
  std::vector<cv::Rect> hits;
  std::vector<int> neighbours;
  cv::Mat small;
  for (const HaarRegion& region : request.regions) {
    const int side = std::max(region.gray.cols, region.gray.rows);
    const double s = side > params_.max_region_side
                         ? static_cast<double>(params_.max_region_side) / side
                         : 1.0;
    if (s < 1.0) {
      cv::resize(region.gray, small, cv::Size(), s, s, cv::INTER_AREA);
    } else {
      small = region.gray;
    }
    cv::equalizeHist(small, small);
    cascade_.detectMultiScale(small, hits, neighbours, params_.scale_factor,
                              params_.min_neighbors, 0,
                              cv::Size(params_.min_size, params_.min_size));
    for (size_t i = 0; i < hits.size(); ++i) {
      const cv::Rect& h = hits[i];
      HaarDetection d;
      d.rect = cv::Rect(region.rect.x + static_cast<int>(h.x / s),
                        region.rect.y + static_cast<int>(h.y / s),
                        static_cast<int>(h.width / s), static_cast<int>(h.height / s));
      d.neighbours = i < neighbours.size() ? neighbours[i] : 0;
      out.push_back(d);
    }
  }
  return out;
}

HaarFallback::HaarFallback(const HaarParams& params)
    : HaarFallback(params, [det = std::make_shared<HaarCascadeDetector>(params)](
                               const HaarRequest& r) { return det->detect(r); }) {}

HaarFallback::HaarFallback(const HaarParams& params, HaarDetectFn detect)
    : params_(params), detect_(std::move(detect)) {
  if (!detect_) throw std::invalid_argument("HaarFallback needs a detector");
  if (!params_.asynchronous) return;
  worker_ = std::thread([this] { workerLoop(); });
  if (params_.idle_priority) {
    // Lowering a thread's policy needs no privilege; SCHED_IDLE (Linux) has no priority
    // levels, so sched_priority must be 0. Set here, not in the worker, so that the
    // outcome is known when the constructor returns.
    sched_param sp{};
    const int err = pthread_setschedparam(worker_.native_handle(), SCHED_IDLE, &sp);
    if (err != 0) priority_error_ = std::string("SCHED_IDLE: ") + std::strerror(err);
  }
}

HaarFallback::~HaarFallback() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (worker_.joinable()) worker_.join();
}

HaarResult HaarFallback::run(const HaarRequest& request) {
  const auto t0 = std::chrono::steady_clock::now();
  HaarResult result;
  result.frame_id = request.frame_id;
  result.stamp = request.stamp;
  result.detections = detect_(request);
  result.elapsed_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

void HaarFallback::submit(HaarRequest request) {
  if (!params_.asynchronous) {
    HaarResult result = run(request);
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.completed;
    stats_.last_cascade_ms = result.elapsed_ms;
    result_ = std::move(result);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (pending_) ++stats_.replaced;  // never started: the newer frame matters more
    pending_ = std::move(request);
  }
  wake_.notify_one();
}

void HaarFallback::workerLoop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return stop_ || pending_.has_value(); });
    if (stop_) return;
    HaarRequest request = std::move(*pending_);
    pending_.reset();
    lock.unlock();
    HaarResult result;
    try {
      result = run(request);
    } catch (const std::exception&) {
      // A failing cascade must not kill the thread; this frame simply gets no fallback.
      result.frame_id = request.frame_id;
      result.stamp = request.stamp;
    }
    lock.lock();
    ++stats_.completed;
    stats_.last_cascade_ms = result.elapsed_ms;
    result_ = std::move(result);
  }
}

std::optional<HaarResult> HaarFallback::poll() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::optional<HaarResult> out = std::move(result_);
  result_.reset();
  return out;
}

std::optional<HaarResult> HaarFallback::pollFresh(uint64_t frame_id, double stamp) {
  std::optional<HaarResult> r = poll();
  // None, or from a reset stream (frame ids and stamps start again lower).
  if (!r || r->frame_id > frame_id || r->stamp > stamp) return std::nullopt;
  if (!(stamp - r->stamp <= params_.max_latency)) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.stale;
    return std::nullopt;
  }
  return r;
}

HaarStats HaarFallback::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

std::string HaarFallback::workerPriorityError() const { return priority_error_; }

uint64_t HaarFallback::droppedRequests() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_.replaced;
}

}  // namespace pdt
