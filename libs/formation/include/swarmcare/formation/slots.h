// Formation shapes: where the followers of a team drive, as offsets in the leader's frame
// (x ahead, y left; libs/common/types.h). The supervisor assigns them (RoleAssignment); without a
// supervisor the launcher's plan writes the same offsets into each node's configuration, so both
// ways of running a team drive the same slots.
//
//   column        follower k (1-based) at k·spacing behind the leader — taken along the leader's
//                 trail by the robot node, so the column walks where the leader drove;
//   wedge         followers alternately left and right on the two arms of a 60° V opening
//                 backwards from the leader: rank r = ceil(k/2) at r·spacing along its arm;
//   line abreast  followers alternately left and right of the leader, rank r at r·spacing.
#pragma once

#include <string_view>
#include <vector>

#include "swarmcare/common/types.h"

namespace swarmcare::formation {

enum class Shape { kColumn, kWedge, kLineAbreast };

std::string_view ShapeName(Shape shape);

// Offsets of followers 1..follower_count, in order. Throws std::invalid_argument for a negative
// count or a non-positive spacing.
std::vector<Vec2> FollowerSlotOffsets(Shape shape, int follower_count, double spacing_m);

}  // namespace swarmcare::formation
