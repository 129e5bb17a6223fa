// Haar upper-body fallback (paper section 3.2): run only when the HOG layer found nobody,
// on the image regions where a person could still be (e.g. blobs the filter rejected for
// touching a wall). Asynchronous by default, as in the paper: a worker thread with a
// single-slot queue, so the caller never waits for the cascade; a result comes back
// tagged with its frame id and the caller uses it only while it is fresh enough.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/objdetect.hpp>

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace pdt {

struct HaarParams {
  // From Debian's opencv-data (Kruppa et al. upper-body cascade, 22x18 window).
  std::string cascade_path = "/usr/share/opencv4/haarcascades/haarcascade_upperbody.xml";
  bool asynchronous = true;      // false: run in the caller's thread (offline evaluation)
  // The worker thread at SCHED_IDLE: on a core it shares with the frame's stages it gets
  // only the time they leave, so a 20-30 ms cascade never stretches a frame's latency
  // (default true).
  bool idle_priority = true;
  // A result is used while its frame is at most this much older than the current one, in
  // stamp time, not frames: a camera at 30 Hz or one that drops frames keeps the same
  // staleness bound (default 0.1 s: one frame at 15 Hz plus jitter).
  double max_latency = 0.1;      // s
  double scale_factor = 1.1;     // cascade pyramid step (default 1.1)
  int min_neighbors = 3;         // merged raw hits needed for a detection (default 3)
  int max_region_side = 200;     // px: larger regions are downscaled to this first (default 200)
  int min_size = 24;             // px in the (downscaled) region: smallest window tried
};

struct HaarDetection {
  cv::Rect rect;       // full-image pixels
  int neighbours = 0;  // raw cascade hits merged into this one (the confidence)
};

// One region, already grey and cropped (a copy: the caller's image may be reused).
struct HaarRegion {
  cv::Rect rect;  // full-image pixels
  cv::Mat gray;   // CV_8UC1 crop of `rect`
};

struct HaarRequest {
  uint64_t frame_id = 0;
  double stamp = 0.0;  // s, the frame's time
  std::vector<HaarRegion> regions;
};

struct HaarResult {
  uint64_t frame_id = 0;
  double stamp = 0.0;  // s, of the request's frame
  std::vector<HaarDetection> detections;
  double elapsed_ms = 0.0;  // worker time spent on this request
};

// What the fallback has done since it was made (diagnostics).
struct HaarStats {
  uint64_t completed = 0;     // cascade runs finished
  uint64_t replaced = 0;      // requests replaced before the worker took them
  uint64_t stale = 0;         // finished results dropped by pollFresh as too old
  double last_cascade_ms = 0.0;  // worker time of the newest finished run
};

using HaarDetectFn = std::function<std::vector<HaarDetection>(const HaarRequest&)>;

// Crops `regions` (clipped to the image, empty ones dropped) from `bgr` into a request.
HaarRequest makeHaarRequest(uint64_t frame_id, const cv::Mat& bgr,
                            const std::vector<cv::Rect>& regions, double stamp = 0.0);

// The cascade itself. Throws std::runtime_error naming the path if it cannot be loaded.
class HaarCascadeDetector {
 public:
  explicit HaarCascadeDetector(const HaarParams& params);
  std::vector<HaarDetection> detect(const HaarRequest& request);

 private:
  HaarParams params_;
  cv::CascadeClassifier cascade_;
};

class HaarFallback {
 public:
  explicit HaarFallback(const HaarParams& params);  // cascade from params.cascade_path
  HaarFallback(const HaarParams& params, HaarDetectFn detect);  // injected (tests)
  ~HaarFallback();
  HaarFallback(const HaarFallback&) = delete;
  HaarFallback& operator=(const HaarFallback&) = delete;

  // Asynchronous: hands the request to the worker and returns at once; a request the
  // worker has not started yet is replaced (counted in droppedRequests). Synchronous:
  // runs it now and the result is ready for the next poll().
  void submit(HaarRequest request);
  // The newest finished result not yet taken, if any.
  std::optional<HaarResult> poll();
  // poll(), keeping the result only if its frame is not after `frame_id` and its stamp is
  // in [stamp - max_latency, stamp]; older results (and ones from a reset stream) are dropped.
  std::optional<HaarResult> pollFresh(uint64_t frame_id, double stamp);

  uint64_t droppedRequests() const;
  HaarStats stats() const;
  bool asynchronous() const { return params_.asynchronous; }
  // Empty while the worker runs as asked (or there is none); else why it could not be
  // lowered to idle priority (the worker then runs at the caller's priority).
  std::string workerPriorityError() const;

 private:
  void workerLoop();
  HaarResult run(const HaarRequest& request);

  HaarParams params_;
  HaarDetectFn detect_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<HaarRequest> pending_;
  std::optional<HaarResult> result_;
  HaarStats stats_;
  std::string priority_error_;  // written once, in the constructor
  bool stop_ = false;
  std::thread worker_;
};

}  // namespace pdt
