// Filing through a narrow passage: when a doorway or corridor is narrower than the formation,
// the followers fall in behind the leader one after another on its trail, in their assignment
// order and `column_spacing_m` apart, and spread out again after it.
//
// Every follower builds the same plan from the same assignment and moves through it by one shared
// measure, the filing progress (metres), so the moves of different followers never cross:
//   phase 1, depth: each follower drops back (or closes up) along the trail to its place in the
//            column and keeps its side offset; this phase lasts as long as the largest change of
//            depth of any follower, for all of them;
//   phase 2, side: then each moves in onto the trail.
// Spreading out is the same path backwards (side first, then depth). Pure geometry: the robot node
// decides when to file (the leader's scouted passage width) and how fast progress runs.
#pragma once

#include <cstddef>
#include <vector>

#include "swarmcare/common/types.h"

namespace swarmcare::formation {

class FilingPlan {
 public:
  // follower_offsets: the formation's slots (leader frame: x ahead, y left) in assignment order.
  explicit FilingPlan(const std::vector<Vec2>& follower_offsets);

  std::size_t follower_count() const { return offsets_.size(); }
  // The nearest follower's distance from the leader (at least kMinColumnSpacingM).
  double column_spacing_m() const { return column_spacing_m_; }
  // Follower i's place in the column: (i + 1) spacings behind the leader on its trail.
  double column_depth_m(std::size_t follower) const;
  // Progress at which every follower is in the column (0: nothing to do, e.g. already a column).
  double full_progress_m() const { return depth_phase_m_ + side_phase_m_; }
  // Width the formation needs abreast: its widest side offsets plus a body and a margin each side.
  double needed_width_m(double body_radius_m, double margin_m) const;
  // Follower i's offset at a progress in [0, full_progress_m()] (clamped): x = -depth along the
  // trail, y = side offset across it.
  Vec2 OffsetAt(std::size_t follower, double progress_m) const;

  static constexpr double kMinColumnSpacingM = 0.3;

 private:
  std::vector<Vec2> offsets_;
  double column_spacing_m_ = kMinColumnSpacingM;
  double depth_phase_m_ = 0.0;  // the largest change of depth
  double side_phase_m_ = 0.0;   // the largest side offset
};

}  // namespace swarmcare::formation
