// Haar upper-body fallback (paper section 3.2): run only when the HOG layer found nobody,
// on the image regions where a person could still be (e.g. blobs the filter rejected for
// touching a wall). Asynchronous by default, as in the paper: a worker thread with a
// single-slot queue, so the caller never waits for the cascade; a result comes back
// tagged with its frame id and the caller uses it only while it is fresh enough.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/objdetect.hpp>

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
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
  // A region whose picture has not changed since the cascade last ran on it gets that run's
  // detections again instead of a new 20-30 ms run: a robot standing in a room without
  // people would otherwise run the cascade on the same furniture at the camera's rate.
  // Unchanged: nearly the same box (kReuseMinOverlap) and no 8x8-pixel block's mean grey
  // level moved by more than this, in grey levels (0: always run; default 0, shipped 4:
  // camera noise moves a block mean by well under 1 level, a person's arm by tens).
  double reuse_max_grey_step = 0.0;
  // A reused result is at most this old, in stamp time, seconds (default 1.0): the cascade
  // runs at least this often on every region, so a result reused by mistake lasts 1 s.
  double reuse_max_age = 1.0;
};

// The overlap (intersection over the larger box) above which two regions are the same box:
// a blob's box moves by a pixel or two between frames from depth noise alone.
constexpr double kReuseMinOverlap = 0.9;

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
  uint64_t regions_run = 0;     // regions the cascade ran on (the shipped cascade only)
  uint64_t regions_reused = 0;  // regions that got an unchanged region's result instead
  double last_cascade_ms = 0.0;  // worker time of the newest finished run
};

using HaarDetectFn = std::function<std::vector<HaarDetection>(const HaarRequest&)>;

// Crops `regions` (clipped to the image, empty ones dropped) from `bgr` into a request.
HaarRequest makeHaarRequest(uint64_t frame_id, const cv::Mat& bgr,
                            const std::vector<cv::Rect>& regions, double stamp = 0.0);

// True when `now` shows the same picture as `before` (see HaarParams::reuse_max_grey_step).
bool sameRegionPicture(const HaarRegion& before, const HaarRegion& now, double max_grey_step);

// The cascade itself. Throws std::runtime_error naming the path if it cannot be loaded.
// detect() keeps the regions of its last calls (HaarParams::reuse_*), so one instance
// serves one image stream from one thread at a time.
class HaarCascadeDetector {
 public:
  explicit HaarCascadeDetector(const HaarParams& params);
  std::vector<HaarDetection> detect(const HaarRequest& request);
  uint64_t regionsRun() const { return regions_run_; }
  uint64_t regionsReused() const { return regions_reused_; }

 private:
  struct Remembered {
    HaarRegion region;
    double stamp = 0.0;  // of the frame the cascade ran on
    std::vector<HaarDetection> detections;
  };
  std::vector<HaarDetection> runCascade(const HaarRegion& region);
  const Remembered* unchanged(const HaarRegion& region, double stamp) const;

  HaarParams params_;
  cv::CascadeClassifier cascade_;
  std::vector<Remembered> remembered_;
  std::atomic<uint64_t> regions_run_{0};     // read by stats() from another thread
  std::atomic<uint64_t> regions_reused_{0};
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
  HaarFallback(const HaarParams& params, std::shared_ptr<HaarCascadeDetector> cascade,
               HaarDetectFn detect);
  void workerLoop();
  HaarResult run(const HaarRequest& request);

  HaarParams params_;
  std::shared_ptr<HaarCascadeDetector> cascade_;  // null when the detector is injected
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
