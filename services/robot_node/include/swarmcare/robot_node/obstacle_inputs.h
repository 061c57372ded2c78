// The robot node's obstacle data: the latest proximity ranges and Kinect scan (as they arrive
// over the bus), handed to libs/fusion's SectorFusion for the d_i and ḋ_i of eq 8, and the
// Figure-6 check for a person moving in close.
//   - Proximity "no echo" (valid = false in ProximityRanges) is a fresh "nothing in range"
//     (+inf), not a failed sensor (libs/fusion, ProximityRange).
//   - A scan becomes a perception::PerceptionResult again (its eq-8 sectors; a NaN rate is "not
//     yet estimated"); a scan without data in either front sector (a wall nearer than the camera
//     ranges, a dead camera, a rejected frame) goes to the fusion only once the last scan with
//     front data is too old; the fusion counts such a sector covered while its beam has an echo
//     inside the camera's blind zone. It does not refresh the scan's age, the fine sectors or the
//     memory.
//   - With the obstacle memory (libs/fusion obstacle_memory.h), its fine sectors' static points
//     are kept, and each d_i is the nearer of the sensed and the remembered distance.
#pragma once

#include <array>
#include <cstdint>
#include <numbers>
#include <optional>
#include <vector>

#include "swarmcare/fusion/obstacle_memory.h"
#include "swarmcare/fusion/sector_fusion.h"
#include "swarmcare/msgs/messages.h"

namespace swarmcare::robot_node {

struct FusedObstacles {
  std::array<double, 4> distance_m{};
  std::array<double, 2> approach_rate_mps{};  // ḋ_1, ḋ_2
  std::array<bool, 4> remembered{};           // d_i is the obstacle memory's, nearer than sensed
  std::array<bool, 4> too_close{};            // d_i is NearObjectRule's: a fine sector too close for the camera
  bool all_valid = false;                     // every d_i has a fresh source
  bool kinect_fresh = false;                  // the front sectors 1 and 2 have fresh Kinect data
  // Every d_i valid, and what keeps kinect_fresh false is one front sector the camera cannot see
  // into: no valid pixel there in a recent scan, and its beam sees nothing within the camera's
  // blind zone (SectorFusionSettings::kinect_min_range_m). Something nearer than the camera ranges
  // that the beam misses (f_family seed 35: a table leg at the front shoulder), or a lens covered
  // on one side. The other front sector has data: a scan with neither does not refresh ScanFresh.
  bool front_blind = false;
  // kinect_fresh only because the scans of the last kinect_max_age_s have no data in either front
  // sector and both front beams echo inside the camera's blind zone: a wall or a table fills the
  // camera's view, or a person standing within ~0.45 m of it (the Figure-6 test has no Kinect
  // data then). The node lets such a robot turn but not drive forward (RobotNodeCore::Step).
  bool front_dark = false;
};

// Fine sectors the camera reports too close (msgs::SectorStatus::kTooClose: something nearer than
// it ranges fills most of the sector, perception settings.h) in the robot's path: the front sensor
// on that side reads touching_m, so the shape function (eq 9) saturates, F1 brakes, the swept-path
// limit holds the robot and the local-minimum escape may start. Such an object is somewhere
// between the body and the camera's minimum range; a thin table leg there lies between the two
// front beams, which do not see it. `probe_m` (from the camera's floor projection along the
// sector's centre) is where it is taken to be for the test whether it lies in the path.
struct NearObjectRule {
  double camera_x_m = 0.1;          // the fine sectors' origin ahead of the axle centre
  double path_half_width_m = 0.25;  // body radius + the swept-path limit's lateral margin
  double probe_m = 0.15;
  double touching_m = 0.05;         // below d̄: s = 1
};

// The obstacle memory (libs/fusion obstacle_memory.h) as the node uses it: off when not given.
struct ObstacleMemoryUse {
  fusion::ObstacleMemorySettings memory;
  double kinect_origin_x_m = 0.1;  // the fine sectors' origin ahead of the axle centre
  // The wedge round each eq-8 sensor beam that remembered points count in: the perception's
  // eq-8 sector of the Kinect (perception/settings.h, proximity_sector_half_angle_rad).
  double wedge_half_angle_rad = 15.0 * std::numbers::pi / 180.0;
  // ... and, for the two front sensors, the robot's path on their side: the body's radius plus a
  // margin (obstacle_memory.h, NearestForSensor).
  double path_half_width_m = 0.25;
};

class ObstacleInputs {
 public:
  explicit ObstacleInputs(const fusion::SectorFusionSettings& settings,
                          std::optional<ObstacleMemoryUse> memory = std::nullopt,
                          std::optional<NearObjectRule> near_objects = std::nullopt);

  void OnProximity(const msgs::ProximityRanges& ranges);
  // A scan without data in either front sector updates only what the fusion sees (above).
  // `exclude_m` (robot frame, radius exclude_radius_m): a body the memory must not remember (the
  // person a leader follows, a follower's leader).
  void OnScan(const msgs::ObstacleScan& scan, std::optional<Vec2> exclude_m = std::nullopt,
              double exclude_radius_m = 0.0);
  // The robot's own motion since the last call (wheel odometry: the arc length travelled and the
  // turn), for the memory's dead reckoning.
  void AdvanceBy(double distance_m, double turn_rad);
  bool has_memory() const { return memory_.has_value(); }

  FusedObstacles Fuse(std::int64_t now_ns, double forward_speed_mps, double yaw_rate_radps);

  // What counts as a person moving in on the robot (Figure 6's stop).
  struct MovingObstacleTest {
    double distance_m = 0.35;    // from the body edge (body_radius_m is subtracted from ranges
    double body_radius_m = 0.2;  // measured from the camera)
    double speed_mps = 0.25;     // ego-compensated approach faster than this ...
    // ... plus this share of the robot's own turning seen from the sector, |ω|·range: the
    // compensation is exact for a fixed point only; while the robot turns, the nearest point of a
    // static surface slides along it and reads as approaching (perception/types.h, "Limitation").
    // 0 (the default): the bare threshold.
    double ego_motion_share = 0.0;
    double yaw_rate_radps = 0.0;  // the robot's own turning now
    // Bodies the robot knows by their own track (robot frame, radius with a margin): the
    // rehabilitee, and for a follower its leader. A reading whose point lies on one counts only
    // within known_body_distance_m: each has its own rule (her allowed distance and look-ahead),
    // and the leader is followed at a gap inside a passer-by's allowed distance.
    struct KnownBody {
      Vec2 centre_m;
      double radius_m = 0.0;
    };
    std::array<std::optional<KnownBody>, 2> known_bodies{};
    double known_body_distance_m = 0.35;
    double camera_x_m = 0.1;  // the fine sectors' origin ahead of the axle centre (robot frame)
  };
  // Something moving in on the robot within the test's distance: a Kinect sector (the scan no
  // older than max_age_s) that sees an approach on its own faster than the test's speed (plus the
  // turning share), or a side proximity sensor (sectors 0 and 3, as of the last Fuse()) that
  // sees one faster than twice that speed plus its turning sweep, |ω|·(range + body radius).
  // Which sensor saw it (the first found: side beams, front eq-8 sectors, fine sectors), kNone for
  // nothing.
  msgs::StopCause MovingObstacleCause(std::int64_t now_ns, double max_age_s, const MovingObstacleTest& test) const;
  bool MovingObstacleWithin(std::int64_t now_ns, double max_age_s, const MovingObstacleTest& test) const {
    return MovingObstacleCause(now_ns, max_age_s, test) != msgs::StopCause::kNone;
  }

  // Of what the Kinect's fine sectors see up to `ahead_m` ahead on one side (left: y > 0), the
  // smallest lateral distance from the robot's centre line: the room a side slot has in a narrow
  // passage (a door frame ahead, the wall of a corridor). +inf when nothing is seen there or the
  // scan is older than max_age_s.
  double LateralClearance(std::int64_t now_ns, double max_age_s, bool left, double ahead_m) const;

  // The free width across the robot's path up to `ahead_m` ahead as the Kinect's fine sectors see
  // it: the nearest obstacle left of the centre line plus the nearest on the right, each at most
  // half of msgs::kOpenPassageWidthM; what lies within `ignore_radius_m` of `ignore_at` (robot
  // frame, e.g. the person the robot follows) is left out. Open when the scan is stale.
  double PassageWidth(std::int64_t now_ns, double max_age_s, double ahead_m, std::optional<Vec2> ignore_at,
                      double ignore_radius_m) const;

 private:
  bool ScanFresh(std::int64_t now_ns, double max_age_s) const;
  // A side beam's ego-compensated approach over its last kSideWindowS of unbroken echoes (at least
  // kSideMinWindowS of them): the least-squares slope of its range, less the mean of what the
  // robot's own motion explains. NaN without such a window. (RecordSideEchoes keeps them, from
  // Fuse.)
  double SideWindowRate(std::size_t side) const;
  void RecordSideEchoes();
  struct SideEcho {
    double stamp_s;
    double range_m;
    double ego_rate_mps;  // raw − compensated: the approach a fixed point would show
  };
  static constexpr double kSideWindowS = 0.2;
  static constexpr double kSideMinWindowS = 0.1;

  fusion::SectorFusion fusion_;
  ProximityLayout layout_;  // the eq-8 sensor mounts (where remembered distances are taken from)
  std::optional<ObstacleMemoryUse> memory_use_;
  std::optional<NearObjectRule> near_objects_;
  std::optional<fusion::ObstacleMemory> memory_;
  fusion::ProximityRanges proximity_;
  std::optional<perception::PerceptionResult> kinect_;  // the latest scan with front data
  // The latest scan without, if newer (OnScan).
  std::optional<perception::PerceptionResult> kinect_without_front_data_;
  msgs::ObstacleScan scan_;  // for the fine sectors
  fusion::FusedRanges last_fused_{};  // of the last Fuse()
  std::int64_t scan_stamp_ns_ = -1;
  std::array<std::vector<SideEcho>, 2> side_echoes_;  // sensors 0 and 3, oldest first
};

}  // namespace swarmcare::robot_node
