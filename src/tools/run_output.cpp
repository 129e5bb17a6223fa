#include "run_output.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace pdt {

namespace {

void makeDirs(const std::string& dir) {
  for (std::size_t i = 1; i <= dir.size(); ++i) {
    if (i == dir.size() || dir[i] == '/') {
      const std::string part = dir.substr(0, i);
      if (::mkdir(part.c_str(), 0755) != 0 && errno != EEXIST) {
        throw std::runtime_error("cannot create " + part + ": " + std::strerror(errno));
      }
    }
  }
}

std::FILE* open(const std::string& path, const char* header) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  std::fprintf(f, "%s\n", header);
  return f;
}

// Empty cell for "not available".
std::string cell(const std::optional<double>& v) {
  if (!v) return "";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3f", *v);
  return buf;
}

std::string cell(const std::optional<int>& v) { return v ? std::to_string(*v) : ""; }

}  // namespace

const char* layerName(std::uint8_t detector) {
  switch (detector) {
    case DetectedPerson::DETECTOR_HOG: return "hog";
    case DetectedPerson::DETECTOR_HAAR: return "haar";
    case DetectedPerson::DETECTOR_HEAD_SHOULDERS: return "head_shoulders";
    default: return "depth";
  }
}

const char* stateName(TrackState state) {
  switch (state) {
    case TrackState::kConfirmed: return "confirmed";
    case TrackState::kCoasting: return "coasting";
    default: return "tentative";
  }
}

RunWriter::RunWriter(const std::string& dir) : dir_(dir) {
  makeDirs(dir_);
  frames_ = open(dir_ + "/frames.csv",
                 "frame,stamp_ns,odom_x,odom_y,odom_yaw,odom_valid,n_blobs,n_accepted,"
                 "n_detections,n_tracks,haar_requested,floor_source,camera_height,"
                 "camera_pitch_deg,camera_roll_deg,prior_disagrees");
  detections_ = open(dir_ + "/detections.csv",
                     "frame,stamp_ns,det,layer,confidence,x,y,z,cam_x,cam_y,cam_z,bbox_x,bbox_y,"
                     "bbox_w,bbox_h");
  tracks_ = open(dir_ + "/tracks.csv",
                 "frame,stamp_ns,track_id,state,x,y,vx,vy,var_x,var_y,age,hits,misses,matched,reported");
  timings_ = open(dir_ + "/timings.csv",
                  "frame,stamp_ns,segmentation_ms,filter_ms,hog_ms,haar_ms,detector_ms,"
                  "tracker_ms,total_ms");
  estimate_ = open(dir_ + "/estimate.csv", "frame,stamp_ns,found,track_id,x,y,var_x,var_y");
}

RunWriter::~RunWriter() {
  for (std::FILE* f : {frames_, detections_, tracks_, timings_, estimate_}) {
    if (f != nullptr) std::fclose(f);
  }
}

void RunWriter::write(const FrameRecord& r, const DetectedPersonArray& dets,
                      const std::vector<Track>& tracks, double now) {
  const auto f = static_cast<unsigned long long>(r.frame);
  const auto ns = static_cast<unsigned long long>(r.stamp_ns);
  const std::size_t n_tracks = r.tracked ? tracks.size() : 0;
  if (r.odom.valid) {
    std::fprintf(frames_, "%llu,%llu,%.4f,%.4f,%.5f,1,", f, ns, r.odom.pose.x, r.odom.pose.y,
                 r.odom.pose.yaw);
  } else {
    std::fprintf(frames_, "%llu,%llu,,,,0,", f, ns);
  }
  std::fprintf(frames_, "%s,%s,%zu,%zu,%d,", cell(r.n_blobs).c_str(), cell(r.n_accepted).c_str(),
               dets.detections.size(), n_tracks, r.haar_requested ? 1 : 0);
  if (r.floor && r.floor->source != FloorTrackSource::kNone) {
    constexpr double kDeg = 180.0 / 3.14159265358979;
    const FloorPose& p = r.floor->pose;
    // Micrometres and 1e-5 deg: enough to tell whether two runs hold the same floor state
    // (the rostest compares the nodelet graph with this runner only where they do).
    std::fprintf(frames_, "%s,%.6f,%.5f,%.5f,%d\n", floorSourceName(r.floor->source), p.height,
                 p.pitch * kDeg, p.roll * kDeg, r.floor->prior_disagrees ? 1 : 0);
  } else {
    std::fprintf(frames_, "%s,,,,0\n", r.floor ? "none" : "");
  }
  for (const DetectedPerson& d : dets.detections) {
    std::fprintf(detections_, "%llu,%llu,%u,%s,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%u,%u,%u,%u\n",
                 f, ns, d.detection_id, layerName(d.detector), d.confidence, d.position.x,
                 d.position.y, d.position.z, d.position_camera.x, d.position_camera.y,
                 d.position_camera.z, d.bbox_x, d.bbox_y, d.bbox_width, d.bbox_height);
  }
  for (std::size_t i = 0; i < n_tracks; ++i) {
    const Track& t = tracks[i];
    std::fprintf(tracks_, "%llu,%llu,%u,%s,%.4f,%.4f,%.4f,%.4f,%.6g,%.6g,%.3f,%d,%d,%d,%d\n", f, ns,
                 t.id, stateName(t.state), t.kf.x(0), t.kf.x(1), t.kf.x(2), t.kf.x(3),
                 t.kf.P(0, 0), t.kf.P(1, 1), t.age(now), t.hits, t.misses, t.matched ? 1 : 0,
                 t.reported ? 1 : 0);
  }
  const StageTimes& s = r.times;
  std::fprintf(timings_, "%llu,%llu,%s,%s,%s,%s,%.3f,%.3f,%.3f\n", f, ns,
               cell(s.segmentation).c_str(), cell(s.filter).c_str(), cell(s.hog).c_str(),
               cell(s.haar).c_str(), s.detector, s.tracker, s.total);
}

void RunWriter::writeEstimate(const FrameRecord& r, const MBOTpersonGTData& e,
                              std::uint32_t engaged_id) {
  std::fprintf(estimate_, "%llu,%llu,%d,", static_cast<unsigned long long>(r.frame),
               static_cast<unsigned long long>(r.stamp_ns), e.foundperson ? 1 : 0);
  std::fprintf(estimate_, "%s,", engaged_id != 0 ? std::to_string(engaged_id).c_str() : "");
  if (e.foundperson) {
    const auto& p = e.posePerson;
    std::fprintf(estimate_, "%.4f,%.4f,%.6g,%.6g\n", p.pose.position.x, p.pose.position.y,
                 p.covariance[0], p.covariance[7]);
  } else {
    std::fprintf(estimate_, ",,,\n");
  }
}

std::string jsonString(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\u%04x", c);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string jsonObject(const std::vector<std::pair<std::string, std::string>>& fields,
                       int indent) {
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  const std::string close_pad(static_cast<std::size_t>(indent > 0 ? indent - 1 : 0), ' ');
  std::string out = "{";
  for (std::size_t i = 0; i < fields.size(); ++i) {
    out += (i ? ",\n" : "\n") + pad + jsonString(fields[i].first) + ": " + fields[i].second;
  }
  return out + "\n" + close_pad + "}";
}

void RunWriter::writeRunJson(const std::vector<std::pair<std::string, std::string>>& fields) const {
  const std::string path = dir_ + "/run.json";
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  std::fprintf(f, "%s\n", jsonObject(fields).c_str());
  std::fclose(f);
}

}  // namespace pdt
