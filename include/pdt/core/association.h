// Track-to-detection assignment on a cost matrix (rows = tracks, columns = detections).
// An entry of +infinity (or NaN) means "gated out, may never be paired".
#pragma once

#include <Eigen/Core>
#include <vector>

namespace pdt {

// Globally optimal assignment (Hungarian / Kuhn-Munkres with potentials, O(n^2 m) for
// n <= m; rectangular matrices are handled by transposing). It first maximises the number
// of finite pairs, then minimises their summed cost. Returns, per row, the column assigned
// or -1. Costs may be negative.
std::vector<int> solveAssignment(const Eigen::MatrixXd& cost);

// Same, but any row or column may also stay unassigned at `unassigned_cost` each, so a
// pair is used only if cheaper than leaving both free (cost < 2 * unassigned_cost): a
// threshold rule instead of "as many pairs as possible", which would rather pair a track
// with clutter and a neighbour's detection with another track than leave one unmatched.
// Solved as the (rows + cols)^2 problem with dummy rows and columns.
std::vector<int> solveAssignment(const Eigen::MatrixXd& cost, double unassigned_cost);

// The paper's matching: repeatedly pair the globally smallest remaining finite entry
// (nearest first), removing its row and column. Same return convention.
std::vector<int> greedyAssignment(const Eigen::MatrixXd& cost);

// Sum of cost(r, assignment[r]) over assigned rows (for tests and diagnostics).
double assignmentCost(const Eigen::MatrixXd& cost, const std::vector<int>& assignment);

}  // namespace pdt
