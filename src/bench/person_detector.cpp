// Integrated detector timing on real Kinect frames, with full-frame HOG and Haar scans as
// the reference peers (what the blob restriction saves).
//   pdt_person_detector [frame.pcd ...] [--runs N] [--model models/hog_svm_pdt.yml [--both]]
// --model: our SVM alone; with --both, ours or OpenCV's default (HogModel::kBoth).
// Default frames: $PDT_SHARED_DATA/real/{five_people,no_people_desk}.pcd (from
// PointCloudLibrary/pcl, BSD-3-Clause; see /work/shared/data/README.md). The bench links
// pdt_core only, so it reads the organized binary_compressed PCD itself (LZF).
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "pdt/core/person_detector.h"

namespace {

bool lzfDecompress(const uint8_t* in, size_t n_in, uint8_t* out, size_t n_out) {
  const uint8_t* ip = in;
  const uint8_t* const in_end = in + n_in;
  uint8_t* op = out;
  uint8_t* const out_end = out + n_out;
  while (ip < in_end) {
    unsigned ctrl = *ip++;
    if (ctrl < 32) {  // literal run of ctrl + 1 bytes
      ++ctrl;
      if (op + ctrl > out_end || ip + ctrl > in_end) return false;
      std::memcpy(op, ip, ctrl);
      op += ctrl;
      ip += ctrl;
    } else {  // back reference
      unsigned len = ctrl >> 5;
      if (ip >= in_end) return false;
      if (len == 7) len += *ip++;
      if (ip >= in_end) return false;
      const uint8_t* ref = op - ((ctrl & 0x1f) << 8) - 1 - *ip++;
      len += 2;
      if (op + len > out_end || ref < out) return false;
      while (len--) *op++ = *ref++;
    }
  }
  return op == out_end;
}

// Organized XYZRGBA cloud, binary_compressed (as PCL writes it): depth = z, colour = rgba.
bool loadPcd(const std::string& path, cv::Mat& bgr, cv::Mat& depth) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  std::vector<std::string> fields;
  std::vector<int> sizes;
  int width = 0, height = 0;
  std::string line;
  while (std::getline(f, line)) {
    std::istringstream ss(line);
    std::string key, v;
    ss >> key;
    if (key == "FIELDS") {
      while (ss >> v) fields.push_back(v);
    } else if (key == "SIZE") {
      while (ss >> v) sizes.push_back(std::stoi(v));
    } else if (key == "WIDTH") {
      ss >> width;
    } else if (key == "HEIGHT") {
      ss >> height;
    } else if (key == "DATA") {
      ss >> v;
      if (v != "binary_compressed") return false;
      break;
    }
  }
  uint32_t n_comp = 0, n_raw = 0;
  f.read(reinterpret_cast<char*>(&n_comp), 4);
  f.read(reinterpret_cast<char*>(&n_raw), 4);
  std::vector<uint8_t> comp(n_comp), raw(n_raw);
  f.read(reinterpret_cast<char*>(comp.data()), n_comp);
  if (!f || height <= 1 || !lzfDecompress(comp.data(), n_comp, raw.data(), n_raw)) return false;
  const size_t n = static_cast<size_t>(width) * height;
  size_t offset = 0, z_off = 0, c_off = 0;  // the payload is field after field (SoA)
  for (size_t i = 0; i < fields.size() && i < sizes.size(); ++i) {
    if (fields[i] == "z") z_off = offset;
    if (fields[i] == "rgba" || fields[i] == "rgb") c_off = offset;
    offset += n * sizes[i];
  }
  if (offset > raw.size()) return false;
  depth.create(height, width, CV_32FC1);
  bgr.create(height, width, CV_8UC3);
  for (size_t i = 0; i < n; ++i) {
    float z;
    uint32_t c;
    std::memcpy(&z, &raw[z_off + 4 * i], 4);
    std::memcpy(&c, &raw[c_off + 4 * i], 4);
    depth.at<float>(i / width, i % width) =
        std::isfinite(z) && z > 0.0f ? z : std::numeric_limits<float>::quiet_NaN();
    bgr.at<cv::Vec3b>(i / width, i % width) =
        cv::Vec3b(c & 0xff, (c >> 8) & 0xff, (c >> 16) & 0xff);
  }
  return true;
}

struct Stats {
  double median, p90;
};

Stats stats(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v[std::min(v.size() - 1, v.size() * 9 / 10)]};
}

double timeMs(const std::function<void()>& fn) {
  const auto t0 = std::chrono::steady_clock::now();
  fn();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void row(const char* name, const std::vector<double>& v) {
  const Stats s = stats(v);
  std::printf("  %-34s median %7.2f ms   p90 %7.2f ms\n", name, s.median, s.p90);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> frames;
  int runs = 30;
  std::string model;
  bool both = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--both") {
      both = true;
    } else if (a == "--runs" && i + 1 < argc) {
      runs = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--model" && i + 1 < argc) {
      model = argv[++i];
    } else {
      frames.push_back(a);
    }
  }
  if (frames.empty()) {
    const char* env = std::getenv("PDT_SHARED_DATA");
    const std::string dir = env ? env : "/work/shared/data";
    frames = {dir + "/real/five_people.pcd", dir + "/real/no_people_desk.pcd"};
  }
  // One thread: the pipeline runs beside others on a 2-core robot PC, and OpenCV's pool
  // makes these small calls slower and noisier under load.
  cv::setNumThreads(1);
  pdt::PersonDetectorParams params;
  params.haar.asynchronous = false;  // time the cascade too when it runs
  if (!model.empty()) {
    params.hog.model = both ? pdt::HogModel::kBoth : pdt::HogModel::kFile;
    params.hog.model_path = model;
  }
  pdt::PersonDetector detector(params);
  cv::HOGDescriptor full_hog;
  full_hog.setSVMDetector(cv::HOGDescriptor::getDefaultPeopleDetector());
  pdt::HaarCascadeDetector full_haar(params.haar);
  std::printf("HOG model: %s%s; %d runs per frame, 1 OpenCV thread\n",
              model.empty() ? "OpenCV default people detector" : model.c_str(),
              both && !model.empty() ? " + OpenCV default" : "", runs);
  for (const std::string& path : frames) {
    cv::Mat bgr, depth;
    if (!loadPcd(path, bgr, depth)) {
      std::fprintf(stderr, "cannot read %s (organized binary_compressed PCD expected)\n",
                   path.c_str());
      return 1;
    }
    std::vector<double> seg, filt, hog, haar, total, peer_hog, peer_hog_half, peer_haar;
    pdt::PersonDetectionResult res;
    for (int r = 0; r < runs; ++r) {
      res = detector.detect(bgr, depth, pdt::CameraIntrinsics{}, std::nullopt, r, r / 15.0);
      seg.push_back(res.timings.segmentation);
      filt.push_back(res.timings.filter);
      hog.push_back(res.timings.hog);
      haar.push_back(res.timings.haar);
      total.push_back(res.timings.total);
    }
    std::vector<cv::Rect> found;
    for (int r = 0; r < std::max(3, runs / 5); ++r) {
      peer_hog.push_back(timeMs([&] { full_hog.detectMultiScale(bgr, found); }));
      cv::Mat half;
      peer_hog_half.push_back(timeMs([&] {
        cv::resize(bgr, half, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
        full_hog.detectMultiScale(half, found);
      }));
      peer_haar.push_back(timeMs([&] {
        full_haar.detect(pdt::makeHaarRequest(0, bgr, {cv::Rect(0, 0, bgr.cols, bgr.rows)}));
      }));
    }
    std::printf("%s: %zu persons, %zu blobs accepted, %zu rejected\n", path.c_str(),
                res.persons.size(), res.blobs.accepted.size(), res.blobs.rejected.size());
    row("segmentation", seg);
    row("blob filter", filt);
    row("HOG on accepted blobs", hog);
    row("Haar fallback (caller side)", haar);
    row("integrated detector, total", total);
    row("peer: full-frame HOG 640x480", peer_hog);
    row("peer: full-frame HOG at 320x240", peer_hog_half);
    row("peer: Haar upper body, full frame*", peer_haar);
  }
  std::printf("* full frame downscaled to max_region_side = %d px, as a fallback region is\n",
              params.haar.max_region_side);
  return 0;
}
