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

bool sameRegionPicture(const HaarRegion& before, const HaarRegion& now, double max_grey_step) {
  const cv::Rect common = before.rect & now.rect;
  const double larger = std::max(before.rect.area(), now.rect.area());
  if (common.empty() || common.area() < kReuseMinOverlap * larger) return false;
  if (before.gray.type() != CV_8UC1 || now.gray.type() != CV_8UC1 ||
      before.gray.size() != before.rect.size() || now.gray.size() != now.rect.size()) {
    return false;
  }
  // Block means, not pixels: a pixel's noise is a few grey levels, an 8x8 block's mean
  // hardly moves unless something in the picture did.
  const cv::Size blocks(std::max(1, common.width / 8), std::max(1, common.height / 8));
  cv::Mat a, b, step;
  cv::resize(before.gray(common - before.rect.tl()), a, blocks, 0, 0, cv::INTER_AREA);
  cv::resize(now.gray(common - now.rect.tl()), b, blocks, 0, 0, cv::INTER_AREA);
  cv::absdiff(a, b, step);
  double largest = 0.0;
  cv::minMaxLoc(step, nullptr, &largest);
  return largest <= max_grey_step;
}

std::vector<HaarDetection> HaarCascadeDetector::runCascade(const HaarRegion& region) {
  std::vector<HaarDetection> out;
  const int side = std::max(region.gray.cols, region.gray.rows);
  const double s =
      side > params_.max_region_side ? static_cast<double>(params_.max_region_side) / side : 1.0;
  cv::Mat small, equalized;
  if (s < 1.0) {
    cv::resize(region.gray, small, cv::Size(), s, s, cv::INTER_AREA);
  } else {
    small = region.gray;
  }
  cv::equalizeHist(small, equalized);  // not in place: the crop is kept for reuse
  std::vector<cv::Rect> hits;
  std::vector<int> neighbours;
  cascade_.detectMultiScale(equalized, hits, neighbours, params_.scale_factor,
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
  return out;
}

const HaarCascadeDetector::Remembered* HaarCascadeDetector::unchanged(const HaarRegion& region,
                                                                      double stamp) const {
  if (!(params_.reuse_max_grey_step > 0.0)) return nullptr;
  for (const Remembered& r : remembered_) {
    const double age = stamp - r.stamp;  // negative: the stream went back (a looped bag)
    if (!(age >= 0.0 && age <= params_.reuse_max_age)) continue;
    if (sameRegionPicture(r.region, region, params_.reuse_max_grey_step)) return &r;
  }
  return nullptr;
}

std::vector<HaarDetection> HaarCascadeDetector::detect(const HaarRequest& request) {
  std::vector<HaarDetection> out;
  std::vector<Remembered> now;
  for (const HaarRegion& region : request.regions) {
    Remembered entry;
    if (const Remembered* before = unchanged(region, request.stamp)) {
      // The picture and stamp of the run itself, so slow drift adds up against them.
      entry = *before;
      ++regions_reused_;
    } else {
      entry.region = region;
      entry.stamp = request.stamp;
      entry.detections = runCascade(region);
      ++regions_run_;
    }
    out.insert(out.end(), entry.detections.begin(), entry.detections.end());
    now.push_back(std::move(entry));
  }
  if (params_.reuse_max_grey_step > 0.0) remembered_ = std::move(now);
  return out;
}

HaarFallback::HaarFallback(const HaarParams& params)
    : HaarFallback(params, std::make_shared<HaarCascadeDetector>(params), {}) {}

HaarFallback::HaarFallback(const HaarParams& params, HaarDetectFn detect)
    : HaarFallback(params, nullptr, std::move(detect)) {}

HaarFallback::HaarFallback(const HaarParams& params, std::shared_ptr<HaarCascadeDetector> cascade,
                           HaarDetectFn detect)
    : params_(params), cascade_(std::move(cascade)), detect_(std::move(detect)) {
  if (cascade_) detect_ = [c = cascade_.get()](const HaarRequest& r) { return c->detect(r); };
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
  HaarStats s;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    s = stats_;
  }
  if (cascade_) {
    s.regions_run = cascade_->regionsRun();
    s.regions_reused = cascade_->regionsReused();
  }
  return s;
}

std::string HaarFallback::workerPriorityError() const { return priority_error_; }

uint64_t HaarFallback::droppedRequests() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_.replaced;
}

}  // namespace pdt
