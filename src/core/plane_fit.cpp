#include "pdt/core/plane_fit.h"

#include <Eigen/Eigenvalues>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "pdt/core/label_runs.h"

namespace pdt {

namespace {

constexpr float kDegToRad = 3.14159265f / 180.0f;
// Up to this many wall pieces in one plane's box are masked by one comparison each.
constexpr size_t kWallPiecesByCompare = 6;

// Orients the plane so that the camera (origin) is on its positive side.
FloorPlane orientTowardsCamera(const Eigen::Vector3f& n, const Eigen::Vector3f& p0) {
  FloorPlane pl;
  pl.normal = n;
  pl.offset = -n.dot(p0);
  if (pl.offset < 0.0f) {
    pl.normal = -pl.normal;
    pl.offset = -pl.offset;
  }
  return pl;
}

// Least-squares plane (smallest principal axis of the inliers' covariance).
std::optional<FloorPlane> refit(const std::vector<Eigen::Vector3f>& pts, const FloorPlane& pl,
                                const PlaneRansacParams& rp) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sq = Eigen::Matrix3d::Zero();
  int n = 0;
  for (const auto& p : pts) {
    if (!planeInlier(pl, p, rp)) continue;
    const Eigen::Vector3d q = p.cast<double>();
    sum += q;
    sq += q * q.transpose();
    ++n;
  }
  if (n < 3) return std::nullopt;
  const Eigen::Vector3d mean = sum / n;
  const Eigen::Matrix3d cov = sq / n - mean * mean.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  return orientTowardsCamera(es.eigenvectors().col(0).cast<float>(), mean.cast<float>());
}

std::vector<Eigen::Vector3f> gridSamples(const cv::Mat& points, const cv::Mat* mask,
                                         int row_begin, int step, float max_depth) {
  std::vector<Eigen::Vector3f> out;
  for (int r = row_begin; r < points.rows; r += step) {
    const cv::Vec3f* row = points.ptr<cv::Vec3f>(r);
    const uchar* m = mask ? mask->ptr<uchar>(r) : nullptr;
    for (int c = 0; c < points.cols; c += step) {
      const float z = row[c][2];
      if (!(z > 0.0f && z < max_depth) || (m && !m[c])) continue;
      out.emplace_back(row[c][0], row[c][1], z);
    }
  }
  return out;
}

void scoreRange(const Eigen::Vector3f* begin, const Eigen::Vector3f* end, const FloorPlane& pl,
                const PlaneRansacParams& rp, PlaneScore& s) {
  for (const Eigen::Vector3f* p = begin; p != end; ++p) {
    const float h = pl.height(*p), band = rp.inlier_base + rp.inlier_sigmas * depthSigma(p->z());
    s.inliers += std::abs(h) < band;
    s.beyond += h <= -band;
  }
}

}  // namespace

PlaneScore scorePlane(const std::vector<Eigen::Vector3f>& pts, const FloorPlane& pl,
                      const PlaneRansacParams& rp) {
  PlaneScore s;
  scoreRange(pts.data(), pts.data() + pts.size(), pl, rp, s);
  return s;
}

// By blocks: it stops once even all the points left as inliers could not lift the value
// above `to_beat` (with below_weight >= 0 it only falls for points beyond the plane), so
// most hypotheses are given up early.
bool scoreExceeds(const std::vector<Eigen::Vector3f>& pts, const FloorPlane& pl,
                  const PlaneRansacParams& rp, float to_beat, float* value) {
  if (rp.below_weight < 0.0f) {  // points beyond would raise the value: no bound
    *value = scorePlane(pts, pl, rp).value(rp);
    return *value > to_beat;
  }
  constexpr size_t kBlock = 64;
  PlaneScore s;
  for (size_t i = 0; i < pts.size(); i += kBlock) {
    const size_t end = std::min(pts.size(), i + kBlock);
    scoreRange(pts.data() + i, pts.data() + end, pl, rp, s);
    PlaneScore bound = s;
    bound.inliers += static_cast<int>(pts.size() - end);
    if (!(bound.value(rp) > to_beat)) return false;
  }
  *value = s.value(rp);
  return *value > to_beat;
}

std::optional<PlaneFit> fitPlaneRansac(const std::vector<Eigen::Vector3f>& pts,
                                       const PlaneRansacParams& params, const PlaneAccept& accept,
                                       uint32_t seed) {
  if (pts.size() < 3) return std::nullopt;
  std::vector<Eigen::Vector3f> subset;
  const size_t stride = std::max<size_t>(1, pts.size() / std::max(1, params.score_subset));
  for (size_t i = 0; i < pts.size(); i += stride) subset.push_back(pts[i]);

  std::mt19937 rng(seed);
  std::uniform_int_distribution<size_t> pick(0, pts.size() - 1);
  std::optional<FloorPlane> best;
  float best_score = 0.0f;
  for (int it = 0; it < params.iterations; ++it) {
    const Eigen::Vector3f& a = pts[pick(rng)];
    const Eigen::Vector3f n = (pts[pick(rng)] - a).cross(pts[pick(rng)] - a);
    if (n.norm() < 1e-6f) continue;
    const FloorPlane pl = orientTowardsCamera(n.normalized(), a);
    if (!accept(pl)) continue;
    float score = 0.0f;
    if (scoreExceeds(subset, pl, params, best_score, &score)) {
      best_score = score;
      best = pl;
    }
  }
  if (!best) return std::nullopt;
  std::optional<FloorPlane> refined = refit(pts, *best, params);
  if (!refined || !accept(*refined)) refined = best;
  const PlaneScore final_score = scorePlane(pts, *refined, params);
  return PlaneFit{*refined, final_score.inliers, final_score.beyond};
}

std::optional<PlaneFit> fitFloor(const cv::Mat& points, const FloorParams& params) {
  const int row_begin = static_cast<int>(points.rows * (1.0f - params.lower_fraction));
  const std::vector<Eigen::Vector3f> pts = gridSamples(
      points, nullptr, std::max(0, row_begin), std::max(1, params.grid_step),
      params.max_candidate_depth);
  const float cos_max = std::cos(params.max_tilt_deg * kDegToRad);
  const PlaneAccept plausible = [cos_max, &params](const FloorPlane& pl) {
    return -pl.normal.y() > cos_max && pl.offset > params.min_camera_height &&
           pl.offset < params.max_camera_height;
  };
  const std::optional<PlaneFit> fit = fitPlaneRansac(pts, params.ransac, plausible, 0x5eed);
  if (!fit || fit->inliers < params.min_inliers ||
      fit->beyond > params.max_below_fraction * fit->inliers) {
    return std::nullopt;
  }
  return fit;
}

namespace {

// One row of the working image in structure-of-arrays form, with each pixel's inlier band
// (planeInlier's base + sigmas * sigma_z(d), the same for every plane) and whether it is a
// candidate with a depth reading: filled once per row, then tested against every plane.
struct RowBands {
  std::vector<float> x, y, z, band;
  std::vector<uchar> valid;  // 255 = candidate with z > 0
  explicit RowBands(int cols) : x(cols), y(cols), z(cols), band(cols), valid(cols) {}
  void fill(const cv::Vec3f* row, const uchar* cand, int cols, const PlaneRansacParams& rp) {
    for (int c = 0; c < cols; ++c) {
      x[c] = row[c][0];
      y[c] = row[c][1];
      z[c] = row[c][2];
      band[c] = rp.inlier_base + rp.inlier_sigmas * depthSigma(z[c]);
      valid[c] = static_cast<uchar>(-static_cast<int>((cand[c] != 0) & (z[c] > 0.0f)));
    }
  }
};

// out[c] = 255 where the row's pixel c is valid and inside the plane's inlier band
// (planeInlier), else 0. No branches and separate arrays, so the loop vectorises; the
// height is summed in FloorPlane::height's order, so the test is planeInlier's exactly.
void markPlaneBand(const RowBands& rb, int cols, const FloorPlane& pl, uchar* out) {
  const float nx = pl.normal.x(), ny = pl.normal.y(), nz = pl.normal.z(), d = pl.offset;
  const float* x = rb.x.data();
  const float* y = rb.y.data();
  const float* z = rb.z.data();
  const float* band = rb.band.data();
  const uchar* valid = rb.valid.data();
  for (int c = 0; c < cols; ++c) {
    const float h = nx * x[c] + (ny * y[c] + nz * z[c]) + d;  // Eigen's dot: a0 + (a1 + a2)
    out[c] = valid[c] & static_cast<uchar>(-static_cast<int>(std::abs(h) < band[c]));
  }
}

// The terms markWallPieces sums over a piece's points p[0..n) (x, y, z interleaved): the
// area pixel_area z^2 / cos(incidence), the incidence's cosine at least 0.2, and the
// coordinates along the wall and up. Four points at a time with OpenCV's universal
// intrinsics (std::sqrt does not vectorise: errno); each lane does the scalar code's float
// operations in its order (Eigen's dot of 3: a0 + (a1 + a2)), so the values are the same.
void wallTerms(const float* p, int n, const Eigen::Vector3f& normal, const Eigen::Vector3f& along,
               const Eigen::Vector3f& up, float pixel_area, float* area, float* h, float* v) {
  const auto dot = [](const Eigen::Vector3f& a, float x, float y, float z) {
    return a.x() * x + (a.y() * y + a.z() * z);
  };
  int j = 0;
#if CV_SIMD128
  const cv::v_float32x4 nx = cv::v_setall_f32(normal.x()), ny = cv::v_setall_f32(normal.y()),
                        nz = cv::v_setall_f32(normal.z()), ax = cv::v_setall_f32(along.x()),
                        ay = cv::v_setall_f32(along.y()), az = cv::v_setall_f32(along.z()),
                        ux = cv::v_setall_f32(up.x()), uy = cv::v_setall_f32(up.y()),
                        uz = cv::v_setall_f32(up.z()), min_cos = cv::v_setall_f32(0.2f),
                        pa = cv::v_setall_f32(pixel_area);
  for (; j + 4 <= n; j += 4) {
    cv::v_float32x4 x, y, z;
    cv::v_load_deinterleave(p + 3 * j, x, y, z);
    const cv::v_float32x4 s = cv::v_sqrt(x * x + (y * y + z * z));
    const cv::v_float32x4 d = nx * (x / s) + (ny * (y / s) + nz * (z / s));
    // max(abs(d), 0.2) is std::max(0.2f, |d|) for every non-NaN d
    const cv::v_float32x4 cos_inc = cv::v_max(cv::v_abs(d), min_cos);
    cv::v_store(area + j, pa * z * z / cos_inc);
    cv::v_store(h + j, ax * x + (ay * y + az * z));
    cv::v_store(v + j, ux * x + (uy * y + uz * z));
  }
#endif
  for (; j < n; ++j) {
    const float x = p[3 * j], y = p[3 * j + 1], z = p[3 * j + 2];
    const float s = std::sqrt(x * x + (y * y + z * z));
    const float cos_inc = std::max(0.2f, std::abs(dot(normal, x / s, y / s, z / s)));
    area[j] = pixel_area * z * z / cos_inc;
    h[j] = dot(along, x, y, z);
    v[j] = dot(up, x, y, z);
  }
}

// Within `roi`, the connected pieces of `inliers` (8-connected; none reach outside the roi)
// that are larger than a group of people could be are set in `wall_mask`. Only large
// connected pieces of the plane are wall: people at a common depth can share a plane's
// inlier band, but only as scattered strips.
void markWallPieces(const cv::Mat& points, const cv::Mat& inliers, const cv::Rect& roi,
                   const FloorPlane& pl, const Eigen::Vector3f& up, float pixel_area,
                   const WallParams& params, cv::Mat& components,
                   MaskComponentsScratch& component_runs, cv::Mat& piece, cv::Mat& wall_mask) {
  // A view into the reused full-size buffer: maskComponents' create() keeps it.
  components.create(points.size(), CV_32SC1);
  cv::Mat cc = components(roi);
  const int n = maskComponents(inliers(roi), cc, component_runs);
  const Eigen::Vector3f along = pl.normal.cross(up).normalized();
  std::vector<float> area(n, 0.0f), lo_h(n, 1e9f), hi_h(n, -1e9f), lo_v(n, 1e9f),
      hi_v(n, -1e9f);
  // A piece is wall once any of its measures passes its limit, and they only grow (sums of
  // positive areas, running extremes): the rest of a wall's pixels need not be measured,
  // and most pixels belong to walls.
  std::vector<uchar> is_wall(n, 0);
  std::vector<float> run_area(static_cast<size_t>(roi.width)), run_h(run_area.size()),
      run_v(run_area.size());
  for (int r = roi.y; r < roi.br().y; ++r) {
    const float* row = points.ptr<float>(r);
    const int* l = cc.ptr<int>(r - roi.y);
    // By runs of one piece along the row: the run's terms four at a time, then summed in
    // order in locals until the piece is wall.
    for (int c = 0, end = 0; c < roi.width; c = end) {
      const int k = l[c];
      end = runEnd(l, c + 1, roi.width, k);
      if (!k || is_wall[k]) continue;
      const int len = end - c;
      wallTerms(row + 3 * (roi.x + c), len, pl.normal, along, up, pixel_area, run_area.data(),
                run_h.data(), run_v.data());
      float a = area[k], h0 = lo_h[k], h1 = hi_h[k], v0 = lo_v[k], v1 = hi_v[k];
      bool wall = false;
      for (int j = 0; j < len && !wall; ++j) {
        a += run_area[j];
        h0 = std::min(h0, run_h[j]);
        h1 = std::max(h1, run_h[j]);
        v0 = std::min(v0, run_v[j]);
        v1 = std::max(v1, run_v[j]);
        wall = a >= params.min_area || h1 - h0 >= params.min_width || v1 - v0 >= params.min_height;
      }
      area[k] = a;
      lo_h[k] = h0;
      hi_h[k] = h1;
      lo_v[k] = v0;
      hi_v[k] = v1;
      is_wall[k] = wall;
    }
  }
  std::vector<int> walls;
  for (int k = 1; k < n; ++k) {
    if (is_wall[k]) walls.push_back(k);
  }
  cv::Mat out = wall_mask(roi);
  if (walls.size() <= kWallPiecesByCompare) {
    // A plane has one or a few wall pieces: a vectorised label comparison per piece costs
    // less than a table lookup per pixel.
    piece.create(points.size(), CV_8UC1);  // a view of the reused buffer, as `components`
    cv::Mat in_piece = piece(roi);
    for (const int k : walls) {
      cv::compare(cc, k, in_piece, cv::CMP_EQ);
      out |= in_piece;
    }
  } else {
    // 255 per wall piece, 0 for the rest and for label 0: the pass has no branches.
    std::vector<uchar> wall_of(n, 0);
    for (const int k : walls) wall_of[k] = 255;
    for (int r = 0; r < roi.height; ++r) {
      const int* l = cc.ptr<int>(r);
      uchar* o = out.ptr<uchar>(r);
      for (int c = 0; c < roi.width; ++c) o[c] |= wall_of[l[c]];
    }
  }
}

}  // namespace

int findWalls(const cv::Mat& points, const cv::Mat& candidates, const Eigen::Vector3f& up,
              float pixel_area, const WallParams& params, cv::Mat& wall_mask) {
  WallScratch scratch;
  return findWalls(points, candidates, up, pixel_area, params, wall_mask, scratch);
}

int findWalls(const cv::Mat& points, const cv::Mat& candidates, const Eigen::Vector3f& up,
              float pixel_area, const WallParams& params, cv::Mat& wall_mask,
              WallScratch& scratch) {
  wall_mask.create(points.size(), CV_8UC1);
  wall_mask.setTo(0);
  if (!params.enabled) return 0;
  std::vector<Eigen::Vector3f> pts =
      gridSamples(points, &candidates, 0, std::max(1, params.grid_step), 1e9f);
  const float sin_max = std::sin(params.max_normal_tilt_deg * kDegToRad);
  const PlaneAccept vertical = [&](const FloorPlane& pl) {
    return std::abs(pl.normal.dot(up)) < sin_max;
  };
  // The planes first: each round looks only at the samples no earlier plane explains, so
  // the sequence of planes does not depend on the masks made from them below.
  std::vector<FloorPlane> planes;
  for (int w = 0; w < params.max_walls && static_cast<int>(pts.size()) >= params.min_inliers;
       ++w) {
    const std::optional<PlaneFit> fit = fitPlaneRansac(pts, params.ransac, vertical, 0xa11 + w);
    if (!fit || fit->inliers < params.min_inliers) break;
    const FloorPlane& pl = planes.emplace_back(fit->plane);
    pts.erase(std::remove_if(pts.begin(), pts.end(),
                             [&](const Eigen::Vector3f& p) { return planeInlier(pl, p, params.ransac); }),
              pts.end());
  }
  // Then every plane's inlier mask, with each plane's inlier bounding box: components,
  // statistics and the mask only look inside it.
  std::vector<cv::Mat>& inliers = scratch.inliers;
  if (inliers.size() < planes.size()) inliers.resize(planes.size());
  std::vector<int> r0(planes.size(), points.rows), r1(planes.size(), -1),
      c0(planes.size(), points.cols), c1(planes.size(), -1);
  for (size_t i = 0; i < planes.size(); ++i) {
    inliers[i].create(points.size(), CV_8UC1);  // every pixel is written
  }
  // Row by row (the row stays in cache), plane by plane, without branches so that the
  // compiler vectorises the test: most pixels are wall candidates, and this pass was half of
  // findWalls. The boxes are merged once per row from the row's first and last inlier.
  RowBands rb(points.cols);
  for (int r = 0; r < points.rows && !planes.empty(); ++r) {
    rb.fill(points.ptr<cv::Vec3f>(r), candidates.ptr<uchar>(r), points.cols, params.ransac);
    for (size_t i = 0; i < planes.size(); ++i) {
      uchar* m = inliers[i].ptr<uchar>(r);
      markPlaneBand(rb, points.cols, planes[i], m);
      const void* first = std::memchr(m, 255, points.cols);
      if (!first) continue;
      const void* last = memrchr(m, 255, points.cols);  // glibc, as memchr from the end
      r0[i] = std::min(r0[i], r);
      r1[i] = r;
      c0[i] = std::min(c0[i], static_cast<int>(static_cast<const uchar*>(first) - m));
      c1[i] = std::max(c1[i], static_cast<int>(static_cast<const uchar*>(last) - m));
    }
  }
  for (size_t i = 0; i < planes.size(); ++i) {
    if (r1[i] < 0) continue;
    const cv::Rect box(c0[i], r0[i], c1[i] - c0[i] + 1, r1[i] - r0[i] + 1);
    markWallPieces(points, inliers[i], box, planes[i], up, pixel_area, params,
                   scratch.components, scratch.component_runs, scratch.piece, wall_mask);
  }
  return cv::countNonZero(wall_mask);
}

}  // namespace pdt
