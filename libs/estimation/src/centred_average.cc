#include "swarmcare/estimation/centred_average.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace swarmcare::estimation {

CentredAverage::CentredAverage(double half_window_s) : half_window_s_(half_window_s) {
  if (!(half_window_s >= 0.0) || !std::isfinite(half_window_s))
    throw std::invalid_argument("CentredAverage: half_window_s must be finite and >= 0");
}

void CentredAverage::Clear() {
  fixes_.clear();
  next_centre_ = 0;
}

std::vector<Vec2> CentredAverage::Add(double stamp_s, Vec2 position) {
  std::vector<Vec2> ready;
  if (!std::isfinite(stamp_s) || !std::isfinite(position.x) || !std::isfinite(position.y) ||
      (!fixes_.empty() && !(stamp_s > fixes_.back().stamp_s)))
    return ready;
  fixes_.push_back({stamp_s, position});
  // Every fix whose window [t - w, t + w] has closed (a newer fix lies beyond t + w).
  const double reach_s = half_window_s_ + kStampSlackS;
  while (next_centre_ < fixes_.size() && fixes_[next_centre_].stamp_s + reach_s < stamp_s) {
    // As many fixes on each side as both sides have within the window: a symmetric window,
    // exact on a straight walk at steady pace (also at the start, where it shrinks).
    const std::size_t c = next_centre_;
    const double centre_s = fixes_[c].stamp_s;
    std::size_t before = 0, after = 0;
    while (before < c && fixes_[c - before - 1].stamp_s >= centre_s - reach_s) ++before;
    while (c + after + 1 < fixes_.size() && fixes_[c + after + 1].stamp_s <= centre_s + reach_s) ++after;
    const std::size_t k = std::min(before, after);
    Vec2 sum{0.0, 0.0};
    for (std::size_t i = c - k; i <= c + k; ++i) sum = sum + fixes_[i].position;
    ready.push_back((1.0 / static_cast<double>(2 * k + 1)) * sum);
    ++next_centre_;
  }
  // Drop what no later window reaches.
  // (next_centre_ < fixes_.size(): the newest fix's window is still open.)
  while (next_centre_ > 0 && fixes_.front().stamp_s < fixes_[next_centre_].stamp_s - reach_s) {
    fixes_.pop_front();
    --next_centre_;
  }
  return ready;
}

}  // namespace swarmcare::estimation
