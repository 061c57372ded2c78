// One robot's complete control step (Figure 2 of the paper), run every control period:
//   obstacle distances d_i → shape function s(d_i) (eq 9-10) → virtual torques/forces (eq 8)
//   target slot → following law τ_u, F_u (E11)
//   → reference model step (eq 7) → v_d, φ̇_d (saturated) → wheel references (eq 12)
//   → wheel PI (eq 11) → wheel voltages.
// In protective stop the reference is forced to zero (v_d = φ̇_d = 0) so the PI brakes the wheels
// as hard as the voltage limit allows; the reference model restarts from rest afterwards.
// In follow mode a local-minimum escape (local_minimum_escape.h, ControllerParams::escape) may
// replace τ_u and F_u by a boundary-following detour while the robot is blocked; with
// EscapeMethod::kNone, and whenever it is not detouring, the step is the printed law above.
// Non-finite inputs never reach the integrators: NaN distances count as touching, NaN approach
// rates as none, and a non-finite pose, wheel rate or target gives zero volts and a reset.
// Pure: the caller supplies the pose estimate, measured wheel rates and obstacle data, and owns
// timing; nothing here reads a clock or ground truth.
#pragma once

#include <array>
#include <limits>

#include "swarmcare/control/following_law.h"
#include "swarmcare/control/local_minimum_escape.h"
#include "swarmcare/control/params.h"
#include "swarmcare/control/reference_model.h"
#include "swarmcare/control/shape_function.h"
#include "swarmcare/control/swept_path.h"
#include "swarmcare/control/virtual_forces.h"
#include "swarmcare/control/wheel_pi.h"

namespace swarmcare::control {

enum class ControlMode {
  kFollow,          // follow the target slot, avoiding obstacles
  kHold,            // no target: avoid obstacles, no pull (τ_u = F_u = 0), the model decays to rest
  kProtectiveStop,  // brake to standstill
};

struct ControlInputs {
  Pose2D pose;                                  // own pose estimate
  WheelRates measured_wheel_rates;              // from the encoders
  std::array<double, 4> obstacle_distance_m{};  // d_0..d_3 (eq 8 order); +inf = nothing sensed
  std::array<double, 2> approach_rate_mps{};    // ḋ_1, ḋ_2 (negative = approaching)
  FollowTarget target;
  // false: no local-minimum detour towards this target (the printed law; a detour under way
  // ends). A robot making room for the rehabilitee drives away from her: what blocks its front
  // sensors is often her, and a detour round her turns it back towards her (h_family seed 105).
  bool detour_allowed = true;
  // A cap on the forward reference speed v_d from what the node knows and the rangers may not see
  // (the rehabilitee's allowed distance: SpeedLimitBeforeDisc). +∞: none.
  double max_forward_speed_mps = std::numeric_limits<double>::infinity();
  // Per range, false: the swept-path limit keeps nothing of it this step (it still counts it).
  // All four while the robot starts up: it stands and does not know yet whom it follows, what it
  // kept then was often that body, which then walked off while the standing robot could not age
  // the point (a leader stood 5 s, max_memory_s, at the start of real-time runs). One, for a
  // reading that says "somewhere this near", not where (the node's too-close rule).
  std::array<bool, 4> keep_range{true, true, true, true};
};

struct ControlOutputs {
  dynamics::WheelVoltages voltages;
  ReferenceState reference;       // v_d, φ̇_d after this step
  WheelRates wheel_references;    // eq 12
  VirtualForces virtual_forces;   // eq 8
  FollowingInputs following;      // E11, or the escape's detour law while detouring
  EscapeStatus escape;            // the escape's phase (direct = the printed law)
  std::array<double, 4> shape_values{};
};

class Controller {
 public:
  explicit Controller(const ControllerParams& params);

  ControlOutputs Step(const ControlInputs& inputs, ControlMode mode);
  void Reset();

  const ControllerParams& params() const { return params_; }
  const ReferenceState& reference() const { return reference_; }
  const EscapeStatus& escape() const { return escape_.status(); }

 private:
  ControllerParams params_;
  ShapeFunction shape_;
  WheelPi pi_;
  ReferenceState reference_;
  LocalMinimumEscape escape_;
  SweptPathLimiter swept_path_;
};

}  // namespace swarmcare::control
