#include "swarmcare/supervisor/health.h"

#include <algorithm>
#include <cstdio>

namespace swarmcare::supervisor {

namespace {

std::string Fixed(double v, int digits) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

void Append(std::string* out, const std::string& part) {
  if (!out->empty()) *out += "; ";
  *out += part;
}

bool Stopped(msgs::RobotMode mode) {
  return mode == msgs::RobotMode::kStopped || mode == msgs::RobotMode::kProtectiveStop ||
         mode == msgs::RobotMode::kStarting;
}

}  // namespace

const char* StopReasonName(msgs::StopReason reason) {
  switch (reason) {
    case msgs::StopReason::kNone: return "none";
    case msgs::StopReason::kObstacleDataStale: return "obstacle data stale";
    case msgs::StopReason::kTargetStale: return "target stale";
    case msgs::StopReason::kPoseStale: return "pose stale";
    case msgs::StopReason::kPersonTooClose: return "person too close";
    case msgs::StopReason::kNoRole: return "no role";
    case msgs::StopReason::kOperator: return "operator";
    case msgs::StopReason::kAssignmentExpired: return "assignment expired";
    case msgs::StopReason::kRoleUnconfirmed: return "role unconfirmed";
  }
  return "?";
}

const char* StopCauseName(msgs::StopCause cause) {
  switch (cause) {
    case msgs::StopCause::kNone: return "none";
    case msgs::StopCause::kRehabilitee: return "her gap";
    case msgs::StopCause::kSideBeam: return "side beam";
    case msgs::StopCause::kFrontSector: return "front sector";
    case msgs::StopCause::kKinectSector: return "Kinect sector";
  }
  return "?";
}

TeamVerdict AssessTeam(const std::vector<msgs::RobotHealthEntry>& robots,
                       std::uint32_t leader_robot_id, double leader_to_person_m,
                       const HealthThresholds& t) {
  TeamVerdict v;
  const auto leader = std::find_if(robots.begin(), robots.end(), [&](const msgs::RobotHealthEntry& r) {
    return r.robot_id == leader_robot_id;
  });
  if (leader_robot_id == 0 || leader == robots.end()) {
    v.status = msgs::TeamStatus::kLost;
    v.reason = "no leader assigned";
    return v;
  }
  if (!leader->alive) {
    v.status = msgs::TeamStatus::kLost;
    v.reason = "leader " + std::to_string(leader_robot_id) + " stale " +
               (leader->pose_age_s < 0 ? std::string("(never seen)") : Fixed(leader->pose_age_s, 1) + " s");
    return v;
  }
  if (leader_to_person_m >= 0.0 && leader_to_person_m > t.max_leader_to_person_m) {
    v.status = msgs::TeamStatus::kLost;
    v.reason = "leader " + std::to_string(leader_robot_id) + " is " + Fixed(leader_to_person_m, 1) +
               " m from the person";
    return v;
  }

  bool any_live = false, all_live_stopped = true;
  std::string stopped_reasons, degraded;
  for (const msgs::RobotHealthEntry& r : robots) {
    const std::string robot = "robot " + std::to_string(r.robot_id);
    if (!r.alive) {
      Append(&degraded, robot + " stale " +
                            (r.pose_age_s < 0 ? std::string("(never seen)") : Fixed(r.pose_age_s, 1) + " s"));
      continue;
    }
    any_live = true;
    if (Stopped(r.mode))
      Append(&stopped_reasons, robot + " " + StopReasonName(r.stop_reason) +
                                   (r.stop_cause == msgs::StopCause::kNone
                                        ? std::string()
                                        : std::string(" (") + StopCauseName(r.stop_cause) + ")"));
    else
      all_live_stopped = false;
    if (r.status_age_s < 0 || r.status_age_s > t.max_status_age_s)
      Append(&degraded, robot + " status " +
                            (r.status_age_s < 0 ? std::string("missing") : "stale " + Fixed(r.status_age_s, 1) + " s"));
    if (r.input_age_s > t.max_input_age_s)
      Append(&degraded, robot + " input " + Fixed(r.input_age_s, 2) + " s old");
    if (r.slot_error_m > t.max_slot_error_m)
      Append(&degraded, robot + " " + Fixed(r.slot_error_m, 2) + " m off its slot");
    if (r.mode == msgs::RobotMode::kProtectiveStop)
      Append(&degraded, robot + " protective stop (" + StopReasonName(r.stop_reason) + ")");
  }
  if (any_live && all_live_stopped) {
    v.status = msgs::TeamStatus::kStopped;
    v.reason = "every robot stopped: " + stopped_reasons;
    return v;
  }
  if (!degraded.empty()) {
    v.status = msgs::TeamStatus::kDegraded;
    v.reason = degraded;
  }
  return v;
}

}  // namespace swarmcare::supervisor
