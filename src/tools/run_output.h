// The offline runner's output folder (doc/runner_output.md; read by scripts/pdt_eval/runner.py):
// frames.csv, detections.csv, tracks.csv, timings.csv, estimate.csv and run.json.
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "pdt/DetectedPersonArray.h"
#include "pdt/MBOTpersonGTData.h"
#include "pdt/core/floor_tracker.h"
#include "pdt/core/tracker.h"

namespace pdt {

struct StageTimes {  // ms, wall time; nullopt = the stage does not exist in this variant
  std::optional<double> segmentation, filter, hog, haar;
  double detector = 0.0, tracker = 0.0, total = 0.0;
};

struct FrameRecord {
  std::uint64_t frame = 0;
  std::uint64_t stamp_ns = 0;
  OdometryInput odom;
  std::optional<int> n_blobs, n_accepted;  // nullopt for the full-frame baselines
  bool haar_requested = false;
  bool tracked = true;  // false: the tracker dropped the frame (no track rows)
  std::optional<FloorTrackStatus> floor;  // the floor tracker's state; nullopt: baselines
  StageTimes times;
};

class RunWriter {
 public:
  // Creates `dir` (and parents). Throws std::runtime_error when a file cannot be opened.
  explicit RunWriter(const std::string& dir);
  ~RunWriter();
  RunWriter(const RunWriter&) = delete;
  RunWriter& operator=(const RunWriter&) = delete;

  void write(const FrameRecord& rec, const DetectedPersonArray& dets,
             const std::vector<Track>& tracks, double now);
  // estimate.csv: the frame's /mbot_person_estimated_data and the engaged track (0 = none),
  // so the evaluation scores what the robot was told, not a re-derivation from tracks.csv.
  void writeEstimate(const FrameRecord& rec, const MBOTpersonGTData& estimate,
                     std::uint32_t engaged_id);
  // run.json: `fields` are ready JSON values (use jsonString for strings), in this order.
  void writeRunJson(const std::vector<std::pair<std::string, std::string>>& fields) const;

 private:
  std::string dir_;
  std::FILE* frames_ = nullptr;
  std::FILE* detections_ = nullptr;
  std::FILE* tracks_ = nullptr;
  std::FILE* timings_ = nullptr;
  std::FILE* estimate_ = nullptr;
};

std::string jsonString(const std::string& s);
std::string jsonObject(const std::vector<std::pair<std::string, std::string>>& fields,
                       int indent = 1);
// DetectedPerson::DETECTOR_* -> hog | haar | depth | head_shoulders
const char* layerName(std::uint8_t detector);
const char* stateName(TrackState state);       // tentative | confirmed | coasting

}  // namespace pdt
