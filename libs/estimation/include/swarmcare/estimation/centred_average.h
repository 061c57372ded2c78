// A moving average centred on each fix: the trail a leader walks, smoothed without lag.
//
// Why. The leader's slot lies following_distance (1 m, about 2 s at a walking pace) behind the
// person along her trail. A causal filter such as the TargetTracker has to extrapolate: at a
// corner its estimate runs on outwards before it turns (in setup a the leader followed a bulge of
// up to 0.22 m at the loop's first corner; 0.15 m with this average, deploy/scenarios/
// EXPERIMENTS.md). The slot, though, is 2 s in the past, so the trail there can be averaged over
// fixes on both sides of it. A fix's trail point is
// the mean of it and of the k fixes on each side, k as many as both sides have within
// ±half_window_s (1 µs of slack for stamps such as 0.1·i): on a straight walk at a steady pace
// with evenly spaced fixes that is exact. A missing fix makes the window uneven in time (one
// missed fix of 10 Hz at ±0.5 s: about 2 cm at 0.5 m/s), and beyond a gap longer than the window
// the points are the raw fixes. A point is ready with the first fix more than half_window_s
// after its own. Noise: about σ/√(2·half_window·rate + 1), i.e. 5 cm → 1.5 cm at 10 Hz and
// ±0.5 s; a corner of radius R is cut by roughly (v·half_window)²/(6·R).
#pragma once

#include <deque>
#include <vector>

#include "swarmcare/common/types.h"

namespace swarmcare::estimation {

class CentredAverage {
 public:
  // half_window_s: finite, ≥ 0 (0: every fix is its own point); else std::invalid_argument.
  explicit CentredAverage(double half_window_s = 0.5);

  // Adds a fix (stamps increasing; others are ignored) and returns the trail points that became
  // ready, oldest first: one per earlier fix whose window has now closed.
  std::vector<Vec2> Add(double stamp_s, Vec2 position);
  // Forgets every fix (a track that restarted must not be averaged with the old one).
  void Clear();
  std::size_t buffered_fixes() const { return fixes_.size(); }

 private:
  struct Fix {
    double stamp_s;
    Vec2 position;
  };
  static constexpr double kStampSlackS = 1e-6;
  double half_window_s_;
  std::deque<Fix> fixes_;     // from the oldest still needed by a window to the newest
  std::size_t next_centre_ = 0;  // index in fixes_ of the next fix to give a trail point for
};

}  // namespace swarmcare::estimation
