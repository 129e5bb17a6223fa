#include "pdt/core/association.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pdt {

namespace {

bool usable(double c) { return std::isfinite(c); }

// Kuhn-Munkres with row/column potentials u, v (1-based, n <= m): each row is added by a
// Dijkstra-like search for the cheapest augmenting path in reduced costs c - u - v >= 0.
std::vector<int> hungarianRowsLeCols(const Eigen::MatrixXd& a) {
  const int n = static_cast<int>(a.rows());
  const int m = static_cast<int>(a.cols());
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0.0), v(m + 1, 0.0);
  std::vector<int> p(m + 1, 0), way(m + 1, 0);  // p[j]: row matched to column j (0 = none)
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::vector<double> minv(m + 1, inf);
    std::vector<char> used(m + 1, 0);
    do {
      used[j0] = 1;
      const int i0 = p[j0];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double cur = a(i0 - 1, j - 1) - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const int j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> row_to_col(n, -1);
  for (int j = 1; j <= m; ++j) {
    if (p[j] != 0) row_to_col[p[j] - 1] = j - 1;
  }
  return row_to_col;
}

}  // namespace

std::vector<int> solveAssignment(const Eigen::MatrixXd& cost) {
  const int rows = static_cast<int>(cost.rows());
  const int cols = static_cast<int>(cost.cols());
  std::vector<int> result(rows, -1);
  if (rows == 0 || cols == 0) return result;
  // Forbidden entries become one "big" cost larger than any sum of finite ones, so the
  // optimum uses as few of them as possible; they are dropped afterwards. Shifting every
  // entry by the minimum keeps costs >= 0 without changing the optimum (every row of the
  // smaller side is always assigned).
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      if (!usable(cost(r, c))) continue;
      lo = std::min(lo, cost(r, c));
      hi = std::max(hi, cost(r, c));
    }
  }
  if (!std::isfinite(lo)) return result;
  const double big = (hi - lo + 1.0) * (std::min(rows, cols) + 1.0);
  Eigen::MatrixXd a(rows, cols);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) a(r, c) = usable(cost(r, c)) ? cost(r, c) - lo : big;
  }
  const bool transpose = rows > cols;
  const std::vector<int> sol =
      transpose ? hungarianRowsLeCols(a.transpose()) : hungarianRowsLeCols(a);
  for (int k = 0; k < static_cast<int>(sol.size()); ++k) {
    if (sol[k] < 0) continue;
    const int r = transpose ? sol[k] : k;
    const int c = transpose ? k : sol[k];
    if (usable(cost(r, c))) result[r] = c;
  }
  return result;
}

std::vector<int> solveAssignment(const Eigen::MatrixXd& cost, double unassigned_cost) {
  const int n = static_cast<int>(cost.rows());
  const int m = static_cast<int>(cost.cols());
  const double inf = std::numeric_limits<double>::infinity();
  // [ cost        | diag(u) ]   rows: tracks, then one dummy per detection
  // [ diag(u)     |   0     ]   cols: detections, then one dummy per track
  Eigen::MatrixXd a = Eigen::MatrixXd::Constant(n + m, m + n, inf);
  a.topLeftCorner(n, m) = cost;
  a.bottomRightCorner(m, n).setZero();
  for (int i = 0; i < n; ++i) a(i, m + i) = unassigned_cost;
  for (int j = 0; j < m; ++j) a(n + j, j) = unassigned_cost;
  const std::vector<int> full = solveAssignment(a);
  std::vector<int> result(n, -1);
  for (int i = 0; i < n; ++i) {
    if (full[i] >= 0 && full[i] < m) result[i] = full[i];
  }
  return result;
}

std::vector<int> greedyAssignment(const Eigen::MatrixXd& cost) {
  const int rows = static_cast<int>(cost.rows());
  const int cols = static_cast<int>(cost.cols());
  std::vector<int> result(rows, -1);
  std::vector<char> col_used(cols, 0);
  for (int k = 0; k < std::min(rows, cols); ++k) {
    int best_r = -1, best_c = -1;
    double best = std::numeric_limits<double>::infinity();
    for (int r = 0; r < rows; ++r) {
      if (result[r] >= 0) continue;
      for (int c = 0; c < cols; ++c) {
        if (!col_used[c] && usable(cost(r, c)) && cost(r, c) < best) {
          best = cost(r, c);
          best_r = r;
          best_c = c;
        }
      }
    }
    if (best_r < 0) break;
    result[best_r] = best_c;
    col_used[best_c] = 1;
  }
  return result;
}

double assignmentCost(const Eigen::MatrixXd& cost, const std::vector<int>& assignment) {
  double sum = 0.0;
  for (int r = 0; r < static_cast<int>(assignment.size()); ++r) {
    if (assignment[r] >= 0) sum += cost(r, assignment[r]);
  }
  return sum;
}

}  // namespace pdt
