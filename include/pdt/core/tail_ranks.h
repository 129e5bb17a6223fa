// Exact order statistics near the ends of a sample: the blob statistics trim 1 % off each
// side of a blob's heights and widths (ranks 1 %, 99 %, 99.8 %), and selecting those by
// std::nth_element over every point was half of the blob extraction's time on the real
// five-person frame (perf: 6.7 % of detect()'s samples, 6.8 % in extractBlobs itself).
// Only the few values beyond a threshold taken from a sample of the data are selected
// among, which gives the same values at a fraction of the cost.
#pragma once

#include <cstddef>
#include <vector>

namespace pdt {

// out[i] = the value of rank ranks[i] (0-based) of v sorted ascending, as
// std::nth_element(v.begin(), v.begin() + ranks[i], v.end()) gives it. `ranks` ascending,
// each < v.size(); v holds no NaN and may be reordered. `lo` and `hi` are scratch buffers kept
// by the caller so that calls do not allocate.
void selectRanks(std::vector<float>& v, const size_t* ranks, size_t count, float* out,
                 std::vector<float>& lo, std::vector<float>& hi);

// The rank of quantile q (0..1) among n values, rounded to the nearest rank.
size_t quantileRank(size_t n, float q);

}  // namespace pdt
