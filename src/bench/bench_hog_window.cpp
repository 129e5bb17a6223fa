// HOG cost per blob window: pdt's one-window path (one descriptor, every model's SVM on it;
// HogModel::kBoth as shipped) against the peer, cv::HOGDescriptor::detect run once per
// model on the same crop (what pdt did before), in the same run on the same windows.
//   pdt_bench_hog_window [image.png ...] [--runs N]
// Default image: $PDT_SHARED_DATA/real/uc3m_lab/alberto1_rgb.png (a real Kinect colour
// frame; see /work/shared/data/real/README.md). Windows: a person-sized window (the shipped
// scales 1.0 / 0.9 / 1.1 of a 1.7 m person at 2-5 m) on a grid over the image.
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "pdt/core/hog_classifier.h"

namespace {

using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> images;
  int runs = 5;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--runs") == 0 && i + 1 < argc) {
      runs = std::max(1, std::atoi(argv[++i]));
    } else {
      images.emplace_back(argv[i]);
    }
  }
  if (images.empty()) {
    const char* env = std::getenv("PDT_SHARED_DATA");
    const std::string root = env ? env : PDT_SOURCE_DIR "/../shared/data";
    images.push_back(root + "/real/uc3m_lab/alberto1_rgb.png");
  }
  cv::setNumThreads(1);  // one core, as the pipeline's budget is stated
  pdt::HogParams p;
  p.model = pdt::HogModel::kBoth;
  p.model_path = PDT_SOURCE_DIR "/models/hog_svm_pdt.yml";
  p.stop_at_first_hit = false;  // every scale, as for a blob that is no person
  const pdt::HogClassifier ours(p);
  cv::HOGDescriptor file_model, inria;
  pdt::loadHogModel(p.model_path, file_model);
  inria.setSVMDetector(cv::HOGDescriptor::getDefaultPeopleDetector());

  std::vector<double> t_ours, t_peer;
  double max_diff = 0.0;
  int windows = 0;
  for (const std::string& path : images) {
    const cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
    if (bgr.empty()) {
      std::fprintf(stderr, "bench_hog_window: cannot read %s\n", path.c_str());
      return 1;
    }
    for (int run = 0; run < runs; ++run) {
      for (float z = 2.0f; z <= 5.0f; z += 1.0f) {
        const float body = 525.0f * 1.7f / z;
        for (float u = 60.0f; u < bgr.cols - 60.0f; u += 80.0f) {
          const pdt::PersonWindow w{u, 240.0f - 0.4f * body, 240.0f + 0.6f * body};
          auto t0 = Clock::now();
          const auto hit = ours.classify(bgr, w);
          t_ours.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
          double peer_best = -1e9;
          t0 = Clock::now();
          for (const float s : p.scales) {
            const cv::Mat crop = pdt::extractWindowRegion(bgr, w, s, {64, 128}, p.top_margin,
                                                          p.body_height, 0);
            if (crop.empty()) continue;
            for (const cv::HOGDescriptor* hog : {&file_model, &inria}) {
              std::vector<cv::Point> loc;
              std::vector<double> weights;
              hog->detect(crop, loc, weights, -1e9, cv::Size(8, 8), cv::Size(0, 0));
              for (double x : weights) peer_best = std::max(peer_best, x);
            }
          }
          t_peer.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
          if (hit) max_diff = std::max(max_diff, std::abs(hit->score - peer_best));
          ++windows;
        }
      }
    }
  }
  const double a = median(t_ours), b = median(t_peer);
  std::printf("HOG per blob, 3 scales x 2 models (kBoth), %d windows on %zu image(s)\n", windows,
              images.size());
  std::printf("  pdt one-window path     median %.3f ms\n", a);
  std::printf("  peer: detect per model  median %.3f ms\n", b);
  std::printf("  speed-up %.2fx, largest score difference %.2e\n", b / a, max_diff);
  return max_diff < 1e-4 ? 0 : 2;
}
