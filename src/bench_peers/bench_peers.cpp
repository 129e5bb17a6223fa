// The peers benchmark's timing half (scripts/bench_peers.py writes the frame list, pins this
// to one core and scores the output): on the same RGB-D frames, in one run,
//   pdt          the shipped pipeline (config/*.yaml, the configured mounting as the prior,
//                as pdt_offline uses it when a bag has no tf), Haar synchronous, results of
//                unchanged windows not reused (each run of a frame is timed as new);
//   pcl_gbpd     PCL's GroundBasedPeopleDetectionApp with its HOG SVM, the floor as PCL's
//                test gives it (five_people only) ...
//   pcl_gbpd_ransac  ... and the floor estimated by RANSAC on the cloud;
//   hog_full     OpenCV's full-frame HOG (default people detector, detectMultiScale);
//   haar_full    OpenCV's full-frame Haar upper-body cascade.
// Each method runs `runs` times per frame; every time is written, the detections of the
// last run. Output CSV: frame,method,run,ms,ms_haar,det,cx,cy,cz (camera optical frame, m;
// empty det = no detection in that run).
//   pdt_bench_peers FRAMES.tsv OUT.csv [--runs N] [--config DIR] [--pcl-svm FILE]
// FRAMES.tsv columns: id, rgb png, 16-bit depth png (mm), fx, fy, cx, cy, pcl_floor
// (a,b,c,d or "-"). The cloud PCL needs is built outside its timing (favouring PCL).
#include <pcl/ModelCoefficients.h>
#include <pcl/people/ground_based_people_detection_app.h>
#include <pcl/point_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "pdt/core/person_detector.h"
#include "pdt/config/pipeline_config.h"

namespace {

using Clock = std::chrono::steady_clock;
using Cloud = pcl::PointCloud<pcl::PointXYZRGBA>;

struct Frame {
  std::string id, rgb_path, depth_path;
  pdt::CameraIntrinsics k;
  std::vector<float> pcl_floor;  // empty: none given
  cv::Mat bgr, depth_m;          // depth: CV_32F metres, NaN invalid
};

struct Detection {
  Eigen::Vector3f c;
};

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

std::vector<Frame> readFrames(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot read " + path);
  std::vector<Frame> out;
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    Frame fr;
    std::string floor;
    s >> fr.id >> fr.rgb_path >> fr.depth_path >> fr.k.fx >> fr.k.fy >> fr.k.cx >> fr.k.cy >> floor;
    if (!s) throw std::runtime_error("bad line in " + path + ": " + line);
    if (floor != "-") {
      std::replace(floor.begin(), floor.end(), ',', ' ');
      std::istringstream fs(floor);
      float v;
      while (fs >> v) fr.pcl_floor.push_back(v);
    }
    fr.bgr = cv::imread(fr.rgb_path, cv::IMREAD_COLOR);
    const cv::Mat d16 = cv::imread(fr.depth_path, cv::IMREAD_ANYDEPTH);
    if (fr.bgr.empty() || d16.empty() || d16.type() != CV_16UC1 || d16.size() != fr.bgr.size()) {
      throw std::runtime_error("frame " + fr.id + ": unreadable or mismatched images");
    }
    d16.convertTo(fr.depth_m, CV_32F, 1e-3);
    fr.depth_m.setTo(std::numeric_limits<float>::quiet_NaN(), d16 == 0);
    out.push_back(std::move(fr));
  }
  return out;
}

Cloud::Ptr toCloud(const Frame& f) {
  Cloud::Ptr c(new Cloud(f.bgr.cols, f.bgr.rows));
  c->is_dense = false;
  for (int v = 0; v < f.bgr.rows; ++v) {
    for (int u = 0; u < f.bgr.cols; ++u) {
      pcl::PointXYZRGBA& p = c->at(u, v);
      const float z = f.depth_m.at<float>(v, u);
      const cv::Vec3b col = f.bgr.at<cv::Vec3b>(v, u);
      p.r = col[2];
      p.g = col[1];
      p.b = col[0];
      p.a = 255;
      if (std::isfinite(z) && z > 0.0f) {
        p.x = (u - f.k.cx) * z / f.k.fx;
        p.y = (v - f.k.cy) * z / f.k.fy;
        p.z = z;
      } else {
        p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
      }
    }
  }
  return c;
}

// The floor for PCL: the largest plane within 30 deg of the camera's y axis (RANSAC, 3 cm),
// oriented as PCL's test writes it (normal towards +y, the camera above it: d < 0).
std::vector<float> ransacFloor(const Cloud::Ptr& cloud) {
  pcl::SACSegmentation<pcl::PointXYZRGBA> seg;
  seg.setOptimizeCoefficients(true);
  seg.setModelType(pcl::SACMODEL_PERPENDICULAR_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setAxis(Eigen::Vector3f(0.0f, 1.0f, 0.0f));
  seg.setEpsAngle(30.0 * M_PI / 180.0);
  seg.setDistanceThreshold(0.03);
  seg.setMaxIterations(200);
  Cloud::Ptr valid(new Cloud);
  for (size_t i = 0; i < cloud->size(); i += 4) {  // every 4th point: a sample is plenty
    if (std::isfinite((*cloud)[i].z)) valid->push_back((*cloud)[i]);
  }
  seg.setInputCloud(valid);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coeff;
  seg.segment(inliers, coeff);
  if (coeff.values.size() != 4 || inliers.indices.size() < 500) return {};
  std::vector<float> g(coeff.values.begin(), coeff.values.end());
  if (g[1] < 0.0f) {
    for (float& v : g) v = -v;
  }
  return g;
}

// A box's camera-frame centre: the median depth of its central third, back-projected.
Detection fromBox(const Frame& f, const cv::Rect& r) {
  const cv::Rect c = cv::Rect(r.x + r.width / 3, r.y + r.height / 3, std::max(1, r.width / 3),
                              std::max(1, r.height / 3)) & cv::Rect(0, 0, f.bgr.cols, f.bgr.rows);
  std::vector<float> z;
  for (int v = c.y; v < c.br().y; ++v) {
    for (int u = c.x; u < c.br().x; ++u) {
      const float d = f.depth_m.at<float>(v, u);
      if (std::isfinite(d)) z.push_back(d);
    }
  }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  if (z.empty()) return {Eigen::Vector3f(nan, nan, nan)};
  std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
  const float d = z[z.size() / 2];
  const float u = r.x + 0.5f * r.width, v = r.y + 0.5f * r.height;
  return {Eigen::Vector3f((u - f.k.cx) * d / f.k.fx, (v - f.k.cy) * d / f.k.fy, d)};
}

struct Writer {
  std::FILE* out;
  void row(const std::string& frame, const char* method, int run, double ms, double ms_haar,
           const std::vector<Detection>& dets, bool last) {
    if (!last || dets.empty()) {
      std::fprintf(out, "%s,%s,%d,%.4f,%.4f,,,,\n", frame.c_str(), method, run, ms, ms_haar);
      return;
    }
    for (size_t i = 0; i < dets.size(); ++i) {
      std::fprintf(out, "%s,%s,%d,%.4f,%.4f,%zu,%.4f,%.4f,%.4f\n", frame.c_str(), method, run, ms,
                   ms_haar, i, dets[i].c.x(), dets[i].c.y(), dets[i].c.z());
    }
  }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: pdt_bench_peers FRAMES.tsv OUT.csv [--runs N] [--config DIR] "
                         "[--pcl-svm FILE]\n");
    return 1;
  }
  int runs = 5;
  std::string config = PDT_SOURCE_DIR "/config";
  std::string pcl_svm = PDT_SOURCE_DIR "/../shared/data/real/pcl_people_hog_svm.yaml";
  for (int i = 3; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--runs")) runs = std::max(1, std::atoi(argv[i + 1]));
    if (!std::strcmp(argv[i], "--config")) config = argv[i + 1];
    if (!std::strcmp(argv[i], "--pcl-svm")) pcl_svm = argv[i + 1];
  }
  cv::setNumThreads(1);
  try {
    const std::vector<Frame> frames = readFrames(argv[1]);
    pdt::PipelineConfig cfg = pdt::loadPipelineConfig(config);
    cfg.detector.haar.asynchronous = false;  // its cost is reported as ms_haar
    // Each frame is given `runs` times: with the reuse of unchanged windows' results (HOG and
    // Haar), every run after the first would be a repeat of a still scene, and none of the
    // peers has that. Each run is timed as a new picture.
    cfg.detector.hog_reuse.max_grey_step = 0.0;
    cfg.detector.haar.reuse_max_grey_step = 0.0;
    const std::optional<Eigen::Isometry3f> prior =
        cfg.camera.mounting_source == "none" ? std::nullopt
                                             : std::optional<Eigen::Isometry3f>(cfg.camera.mounting());
    pcl::people::PersonClassifier<pcl::RGB> classifier;
    if (!classifier.loadSVMFromFile(pcl_svm)) throw std::runtime_error("PCL SVM " + pcl_svm);
    cv::HOGDescriptor hog;
    hog.setSVMDetector(cv::HOGDescriptor::getDefaultPeopleDetector());
    cv::CascadeClassifier haar(cfg.detector.haar.cascade_path);
    if (haar.empty()) throw std::runtime_error("cascade " + cfg.detector.haar.cascade_path);
    std::FILE* out = std::fopen(argv[2], "w");
    if (!out) throw std::runtime_error(std::string("cannot write ") + argv[2]);
    Writer w{out};
    std::fprintf(out, "frame,method,run,ms,ms_haar,det,cx,cy,cz\n");
    for (const Frame& f : frames) {
      std::fprintf(stderr, "[bench peers] %s\n", f.id.c_str());
      pdt::PersonDetector det(cfg.detector);
      for (int r = 0; r < runs; ++r) {
        const auto t0 = Clock::now();
        const pdt::PersonDetectionResult res = det.detect(f.bgr, f.depth_m, f.k, prior, r, r / 15.0);
        const double ms = msSince(t0);
        std::vector<Detection> d;
        for (const pdt::PersonDetection& p : res.persons) d.push_back({p.position_camera});
        w.row(f.id, "pdt", r, ms - res.timings.haar, res.timings.haar, d, r + 1 == runs);
      }
      const Cloud::Ptr cloud = toCloud(f);
      Eigen::Matrix3f K;
      K << f.k.fx, 0.0f, f.k.cx, 0.0f, f.k.fy, f.k.cy, 0.0f, 0.0f, 1.0f;
      const auto gbpd = [&](const char* name, const std::function<std::vector<float>()>& floor) {
        for (int r = 0; r < runs; ++r) {
          const auto t0 = Clock::now();
          std::vector<float> g = floor();
          std::vector<Detection> d;
          if (g.size() == 4) {
            pcl::people::GroundBasedPeopleDetectionApp<pcl::PointXYZRGBA> app;
            app.setVoxelSize(0.06f);
            app.setIntrinsics(K);
            app.setClassifier(classifier);
            app.setPersonClusterLimits(1.3f, 2.3f, 0.1f, 8.0f);  // PCL's test's values
            Cloud::Ptr in = cloud;
            app.setInputCloud(in);
            Eigen::VectorXf gc = Eigen::Map<Eigen::VectorXf>(g.data(), 4);
            app.setGround(gc);
            std::vector<pcl::people::PersonCluster<pcl::PointXYZRGBA>> clusters;
            app.compute(clusters);
            for (auto& c : clusters) {
              if (c.getPersonConfidence() > -1.5f) d.push_back({c.getTCenter()});
            }
          }
          w.row(f.id, name, r, msSince(t0), 0.0, d, r + 1 == runs);
        }
      };
      if (f.pcl_floor.size() == 4) gbpd("pcl_gbpd", [&] { return f.pcl_floor; });
      gbpd("pcl_gbpd_ransac", [&] { return ransacFloor(cloud); });
      for (int r = 0; r < runs; ++r) {
        std::vector<cv::Rect> boxes;
        auto t0 = Clock::now();
        hog.detectMultiScale(f.bgr, boxes, 0.0, cv::Size(8, 8), cv::Size(0, 0), 1.05, 2.0);
        double ms = msSince(t0);
        std::vector<Detection> d;
        for (const cv::Rect& b : boxes) d.push_back(fromBox(f, b));
        w.row(f.id, "hog_full", r, ms, 0.0, d, r + 1 == runs);
        cv::Mat grey;
        t0 = Clock::now();
        cv::cvtColor(f.bgr, grey, cv::COLOR_BGR2GRAY);
        haar.detectMultiScale(grey, boxes, 1.1, 3, 0, cv::Size(24, 24));
        ms = msSince(t0);
        d.clear();
        for (const cv::Rect& b : boxes) d.push_back(fromBox(f, b));
        w.row(f.id, "haar_full", r, ms, 0.0, d, r + 1 == runs);
      }
    }
    std::fclose(out);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pdt_bench_peers: %s\n", e.what());
    return 1;
  }
  return 0;
}
