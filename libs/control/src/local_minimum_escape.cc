#include "swarmcare/control/local_minimum_escape.h"

#include <algorithm>
#include <cmath>

namespace swarmcare::control {

namespace {

// A NaN range counts as touching (the shape function's rule): nearest possible.
double Range(double d) { return std::isnan(d) ? 0.0 : d; }

double FrontRange(const std::array<double, 4>& d) { return std::min(Range(d[1]), Range(d[2])); }

}  // namespace

const char* EscapePhaseName(EscapePhase phase) {
  switch (phase) {
    case EscapePhase::kDirect: return "direct";
    case EscapePhase::kTurnAway: return "turn-away";
    case EscapePhase::kFollow: return "follow-boundary";
  }
  return "?";
}

LocalMinimumEscape::LocalMinimumEscape(const ControllerParams& p)
    : params_(p.escape),
      k_theta_nm_per_rad_(p.following.k_theta_nm_per_rad),
      c_v_ns_per_m_(p.reference.c_v_ns_per_m),
      d_max_m_(p.shape.d_max_m),
      dt_s_(p.control_period_s) {}

void LocalMinimumEscape::Reset() {
  status_ = {};
  since_last_detour_s_ = 0.0;
  last_side_ = 0;
  waiting_for_slot_motion_ = false;
  follow_stalled_s_ = 0.0;
}

void LocalMinimumEscape::ReturnToDirect() {
  if (status_.detouring()) Leave();
  status_.blocked_s = 0.0;
}

void LocalMinimumEscape::Leave() {
  last_side_ = status_.side;
  since_last_detour_s_ = 0.0;
  status_.phase = EscapePhase::kDirect;
  status_.side = 0;
  status_.detour_s = 0.0;
  status_.blocked_s = 0.0;
  follow_stalled_s_ = 0.0;
}

bool LocalMinimumEscape::Blocked(const EscapeInputs& in) const {
  // F1 > 0 (something ahead inside the shape band), the slot not reached, and no progress.
  const bool obstacle_ahead = FrontRange(in.obstacle_distance_m) < d_max_m_;
  const double progress_mps = in.reference_speed_mps * std::cos(in.printed.slot_bearing_rad);
  return obstacle_ahead && in.printed.slot_distance_m > params_.min_slot_distance_m &&
         progress_mps < params_.blocked_speed_mps;
}

int LocalMinimumEscape::ChooseSide(const EscapeInputs& in) const {
  if (last_side_ != 0 && since_last_detour_s_ < params_.side_memory_s) return last_side_;
  // Turning left (σ = +1) keeps the boundary on the right: the left must be free to turn into.
  const bool right_free = !(Range(in.obstacle_distance_m[0]) < d_max_m_);
  const bool left_free = !(Range(in.obstacle_distance_m[3]) < d_max_m_);
  if (left_free != right_free) return left_free ? +1 : -1;
  const double bearing = in.printed.slot_bearing_rad;
  if (std::abs(bearing) > params_.side_bearing_deadband_rad) return bearing > 0.0 ? +1 : -1;
  const double right_front = Range(in.obstacle_distance_m[1]);
  const double left_front = Range(in.obstacle_distance_m[2]);
  if (std::abs(right_front - left_front) > params_.side_range_deadband_m)
    return right_front < left_front ? +1 : -1;
  return params_.default_side;
}

bool LocalMinimumEscape::WayToSlotOpen(const EscapeInputs& in) const {
  const double front = FrontRange(in.obstacle_distance_m);
  return std::abs(in.printed.slot_bearing_rad) <= params_.leave_bearing_rad &&
         (front >= params_.front_clear_m || front >= in.printed.slot_distance_m);
}

FollowingInputs LocalMinimumEscape::BoundaryFollowing(const EscapeInputs& in) {
  const double sigma = status_.side;
  const double side_range = Range(in.obstacle_distance_m[sigma > 0 ? 0 : 3]);
  double steering_rad = 0.0, speed_mps = 0.0;
  // Hysteresis: turn away in place until the front is clear of the braking band (front_clear_m).
  // Along the boundary a concave corner starts another turn: an obstacle nearer than the boundary
  // distance itself, or no progress for blocked_time_s with something inside the braking band
  // (F1, eq 8, balances the detour's F_u where β1·(s1 + s2) = C_v·detour_speed, about 0.42 m with
  // the default gains, just short of wall_distance_m). Farther obstacles are left to τ1 and F1.
  const double front_m = FrontRange(in.obstacle_distance_m);
  if (status_.phase == EscapePhase::kFollow)
    follow_stalled_s_ = in.reference_speed_mps < params_.blocked_speed_mps && front_m < params_.front_clear_m
                            ? follow_stalled_s_ + dt_s_
                            : 0.0;
  const bool stalled = follow_stalled_s_ + 0.5 * dt_s_ >= params_.blocked_time_s;
  const bool turn_away = status_.phase == EscapePhase::kTurnAway
                             ? front_m < params_.front_clear_m
                             : front_m < params_.wall_distance_m || stalled;
  if (turn_away) {
    follow_stalled_s_ = 0.0;
    if (status_.phase == EscapePhase::kFollow) ++turns_on_side_;
    const Vec2 position{in.pose.x_m, in.pose.y_m};
    const bool got_on = Norm(position - side_start_m_) >= params_.progress_distance_m;
    const bool switch_side = !got_on && params_.switch_side_after_turns > 0 &&
                             turns_on_side_ >= params_.switch_side_after_turns;
    if (switch_side) {
      // No way round on this side (a corner too close to arc round): the other way.
      status_.side = -status_.side;
      ++status_.side_switches;
    }
    if (got_on || switch_side) {  // count anew from here
      side_start_m_ = position;
      turns_on_side_ = 0;
    }
    status_.phase = EscapePhase::kTurnAway;
    steering_rad = status_.side * params_.turn_away_rad;
  } else {
    status_.phase = EscapePhase::kFollow;
    // No echo (+∞) saturates: a convex corner, arc towards the boundary.
    const double correction = std::clamp(
        params_.wall_gain_rad_per_m * (side_range - params_.wall_distance_m),
        -params_.max_correction_rad, params_.max_correction_rad);
    steering_rad = -sigma * correction;
    speed_mps = params_.detour_speed_mps * std::max(std::cos(steering_rad), 0.0);
  }
  FollowingInputs out = in.printed;  // ρ, e_θ for reports
  out.tau_u_nm = k_theta_nm_per_rad_ * steering_rad;
  out.speed_command_mps = speed_mps;
  out.f_u_n = c_v_ns_per_m_ * speed_mps;
  return out;
}

FollowingInputs LocalMinimumEscape::Step(const EscapeInputs& in) {
  if (params_.method == EscapeMethod::kNone) return in.printed;
  since_last_detour_s_ += dt_s_;

  if (!status_.detouring()) {
    if (waiting_for_slot_motion_) {
      if (Norm(in.target.slot - slot_at_give_up_) < params_.retry_slot_motion_m) return in.printed;
      waiting_for_slot_motion_ = false;
    }
    status_.blocked_s = Blocked(in) ? status_.blocked_s + dt_s_ : 0.0;
    // Half a step of slack: the sum of dt over N steps must reach N·dt despite rounding.
    if (status_.blocked_s + 0.5 * dt_s_ < params_.blocked_time_s) return in.printed;
    status_.side = ChooseSide(in);
    side_start_m_ = {in.pose.x_m, in.pose.y_m};
    turns_on_side_ = 0;
    status_.phase = EscapePhase::kTurnAway;
    status_.detour_s = 0.0;
    status_.blocked_s = 0.0;
    ++status_.detours_started;
  } else {
    status_.detour_s += dt_s_;
    if (in.printed.slot_distance_m <= params_.min_slot_distance_m || WayToSlotOpen(in)) {
      Leave();
      return in.printed;
    }
    if (status_.detour_s + 0.5 * dt_s_ >= params_.max_detour_s) {
      ++status_.detours_given_up;
      waiting_for_slot_motion_ = true;
      slot_at_give_up_ = in.target.slot;
      Leave();
      return in.printed;
    }
  }
  return BoundaryFollowing(in);
}

}  // namespace swarmcare::control
