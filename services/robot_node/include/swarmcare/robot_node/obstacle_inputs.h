// The robot node's obstacle data: the latest proximity ranges and Kinect scan, fused into the
// d_i and ḋ_i of eq 8 (index order 0 right, 1 front-right, 2 front-left, 3 left).
//   d_i: the nearer of the fresh sources covering sensor i's sector — the proximity ray, and for
//        sectors 1 and 2 also the Kinect's sector of the same sensor (a table top between legs is
//        seen only by the Kinect). "No echo" / "clear" count as nothing within range (+inf);
//        "no data" from a source is ignored.
//   ḋ_i (i = 1, 2): the Kinect sector's ego-compensated rate when the Kinect gave d_i (F2 then
//        brakes for obstacles that approach on their own: passers-by); else the low-passed,
//        clipped finite difference of the proximity range (PARAMETERS.md: 20 ms, ±2 m/s), reset
//        when the beam loses its echo so an edge jump cannot produce a spike.
// Inputs are validated by the node before they get here.
#pragma once

#include <array>
#include <cstdint>
#include <limits>

#include "swarmcare/msgs/messages.h"

namespace swarmcare::robot_node {

struct FusedObstacles {
  std::array<double, 4> distance_m{};
  std::array<double, 2> approach_rate_mps{};  // ḋ_1, ḋ_2
  bool proximity_fresh = false;
  bool kinect_fresh = false;
};

class ObstacleInputs {
 public:
  ObstacleInputs(double lowpass_time_constant_s, double clip_mps);

  void OnProximity(const msgs::ProximityRanges& ranges);
  void OnScan(const msgs::ObstacleScan& scan);

  FusedObstacles Fuse(std::int64_t now_ns, double max_age_s) const;

  // A Kinect sector that sees something moving towards the robot on its own faster than
  // `speed_mps` within `distance_m` of the body edge (body_radius_m is subtracted from ranges
  // measured from the camera).
  bool MovingObstacleWithin(std::int64_t now_ns, double max_age_s, double distance_m,
                            double speed_mps, double body_radius_m) const;

  std::int64_t proximity_stamp_ns() const { return proximity_stamp_ns_; }
  std::int64_t scan_stamp_ns() const { return scan_stamp_ns_; }

 private:
  double tau_s_;
  double clip_mps_;
  msgs::ProximityRanges proximity_;
  std::int64_t proximity_stamp_ns_ = -1;
  std::array<double, 2> proximity_rate_mps_{};
  std::array<bool, 2> proximity_rate_valid_{};
  msgs::ObstacleScan scan_;
  std::int64_t scan_stamp_ns_ = -1;
};

}  // namespace swarmcare::robot_node
