#include "pdt/core/tail_ranks.h"

#include <algorithm>
#include <limits>

namespace pdt {

namespace {

// Below this size one nth_element costs less than sampling first.
constexpr size_t kMinSize = 2048;
constexpr size_t kSampleStep = 32;

// After selecting rank k, every element past it is >= it, so the next, higher rank is
// selected among those only: the same values as independent selections over all of `v`.
// `ranks` are ranks of the whole data, whose first `offset` values are not in `v`.
void selectChained(std::vector<float>& v, size_t offset, const size_t* ranks, size_t count,
                   float* out) {
  auto from = v.begin();
  for (size_t i = 0; i < count; ++i) {
    const auto at = v.begin() + static_cast<long>(ranks[i] - offset);
    std::nth_element(from, at, v.end());
    out[i] = *at;
    from = at;
  }
}

}  // namespace

size_t quantileRank(size_t n, float q) {
  return std::min(n - 1, static_cast<size_t>(q * (n - 1) + 0.5f));
}

void selectRanks(std::vector<float>& v, const size_t* ranks, size_t count, float* out,
                 std::vector<float>& lo, std::vector<float>& hi) {
  const size_t n = v.size();
  if (count == 0) return;
  const size_t n_low = static_cast<size_t>(
      std::lower_bound(ranks, ranks + count, n / 2) - ranks);
  // The tails must hold: the n_low lower ranks, the n - (first upper rank) upper values.
  const size_t need_lo = n_low > 0 ? ranks[n_low - 1] + 1 : 0;
  const size_t need_hi = n_low < count ? n - ranks[n_low] : 0;
  if (n < kMinSize || need_lo > n / 8 || need_hi > n / 8) {
    selectChained(v, 0, ranks, count, out);
    return;
  }
  // Thresholds from every 32nd value, with a margin: in a sorted v the values <= t_lo are a
  // prefix and those >= t_hi a suffix, so when a tail holds at least the values its ranks
  // need, a rank's value is the same selected there as in all of v. When it does not (the
  // sample misjudged the tail), all of v is selected from.
  const size_t m = n / kSampleStep;
  lo.clear();
  for (size_t i = 0; i < m; ++i) lo.push_back(v[i * kSampleStep]);
  const auto sample_rank = [m](size_t need) {
    return std::min(m - 1, need / kSampleStep * 5 / 4 + 4);
  };
  const auto select = [&](size_t r) {
    std::nth_element(lo.begin(), lo.begin() + static_cast<long>(r), lo.end());
    return lo[r];
  };
  // A tail without ranks takes nothing (no value is beyond an infinite threshold).
  const float inf = std::numeric_limits<float>::infinity();
  const float t_lo = need_lo > 0 ? select(sample_rank(need_lo)) : -inf;
  const float t_hi = need_hi > 0 ? select(m - 1 - sample_rank(need_hi)) : inf;
  lo.clear();
  hi.clear();
  for (const float x : v) {
    if (x <= t_lo) lo.push_back(x);
    if (x >= t_hi) hi.push_back(x);
  }
  if (lo.size() < need_lo || hi.size() < need_hi) {
    selectChained(v, 0, ranks, count, out);
    return;
  }
  selectChained(lo, 0, ranks, n_low, out);
  selectChained(hi, n - hi.size(), ranks + n_low, count - n_low, out + n_low);
}

}  // namespace pdt
