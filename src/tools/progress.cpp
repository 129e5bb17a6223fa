#include "progress.h"

#include <algorithm>
#include <cmath>

namespace pdt {

void ProgressBar::update(std::size_t done) {
  if (!enabled_) return;
  const auto now = Clock::now();
  if (now - last_draw_ < std::chrono::milliseconds(500)) return;
  last_draw_ = now;
  draw(done);
}

void ProgressBar::finish(std::size_t done) {
  if (!enabled_) return;
  draw(done);
  std::fprintf(stderr, "\n");
}

void ProgressBar::draw(std::size_t done) {
  const double s = std::chrono::duration<double>(Clock::now() - start_).count();
  const double fps = s > 0.0 ? done / s : 0.0;
  const double frac = total_ > 0 ? std::min(1.0, static_cast<double>(done) / total_) : 0.0;
  const int width = 30, filled = static_cast<int>(std::lround(frac * width));
  const double eta = fps > 0.0 && total_ > done ? (total_ - done) / fps : 0.0;
  std::fprintf(stderr, "\r[%s%s] %zu/%zu frames  %5.1f fps  ETA %3.0f:%02.0f ",
               std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), done,
               total_, fps, std::floor(eta / 60.0), std::fmod(std::floor(eta), 60.0));
  std::fflush(stderr);
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * v.size()))];
}

double median(std::vector<double> v) { return percentile(std::move(v), 0.5); }

void RunSummary::addFrame(const FrameRecord& rec, const DetectedPersonArray& dets,
                          const std::vector<Track>& tracks) {
  ++frames;
  for (const DetectedPerson& d : dets.detections) ++detections_by_layer[layerName(d.detector)];
  if (rec.tracked) {
    for (const Track& t : tracks) {
      ids_used.insert(t.id);
      if (t.isConfirmed()) ids_confirmed.insert(t.id);
    }
  }
  const StageTimes& s = rec.times;
  const std::pair<const char*, std::optional<double>> stages[] = {
      {"segmentation", s.segmentation}, {"filter", s.filter}, {"hog", s.hog}, {"haar", s.haar},
      {"detector", s.detector}, {"tracker", s.tracker}, {"total", s.total}};
  for (const auto& [name, v] : stages) {
    if (v) stage_ms[name].push_back(*v);
  }
}

void RunSummary::print(std::FILE* out, double wall_s) const {
  std::fprintf(out, "frames processed   %zu  (%.1f s wall, %.1f fps)\n", frames, wall_s,
               wall_s > 0 ? frames / wall_s : 0.0);
  std::size_t total = 0;
  for (const auto& [k, n] : detections_by_layer) total += n;
  std::fprintf(out, "detections         %zu", total);
  for (const auto& [k, n] : detections_by_layer) std::fprintf(out, "  %s %zu", k.c_str(), n);
  std::fprintf(out, "\ntracks             %zu ids used, %zu confirmed\n", ids_used.size(),
               ids_confirmed.size());
  std::size_t skipped_total = 0;
  for (const auto& [k, n] : skipped) skipped_total += n;
  std::fprintf(out, "frames skipped     %zu", skipped_total);
  for (const auto& [k, n] : skipped) std::fprintf(out, "  [%s: %zu]", k.c_str(), n);
  std::fprintf(out, "\n");
  for (const auto& [k, n] : notes) std::fprintf(out, "%-18s %zu\n", k.c_str(), n);
  std::fprintf(out, "stage (ms/frame)   median      p90\n");
  for (const char* name :
       {"segmentation", "filter", "hog", "haar", "detector", "tracker", "total"}) {
    const auto it = stage_ms.find(name);
    if (it == stage_ms.end() || it->second.empty()) continue;
    std::fprintf(out, "  %-16s %7.2f  %7.2f\n", name, median(it->second),
                 percentile(it->second, 0.9));
  }
}

}  // namespace pdt
