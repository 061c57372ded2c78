// The nonlinear model behind section 3.3 (Figure 4): a robot between two side walls with an
// optional wall ahead, driving at ν0, with the reference model of eq 7 and the virtual forces of
// eq 8 as its only inputs (τ_u = F_u = 0: the following law is an input the analysis leaves out).
//
// Frame of Figure 4: x_s lateral (to the right), y_s forward, φ_s heading (CCW, 0 = straight
// ahead). The side walls are at x = ±(W + L), so W is the distance from the robot's side to each
// wall (for the paper's layout, from each side sensor to its wall); the wall ahead is at
// y = D + L, so D is the distance from the front corners to it.
//
// State z = [φ_s, φ̇_s, x_s, y_s, ẏ_s]:
//   I·φ̈ + C_φ·φ̇ = τ1 + τ2                         (21)
//   ẋ_s = −ν0·sin φ_s                              (25)
//   M·ÿ + C_v·ẏ = −F1 − F2, ḋ_i = d/dt d_i         (30, 32)
// F2's min(ḋ, 0) is taken on its approaching branch (ḋ < 0), where its linearisation holds (ERRATA).
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>

#include "swarmcare/common/types.h"
#include "swarmcare/control/params.h"

namespace swarmcare::stability {

// What the analysis needs of a robot configuration.
struct StabilityParams {
  double inertia_kgm2 = 0.2;  // I
  double mass_kg = 10.0;      // M
  double half_track_m = 0.15; // L
  control::ReferenceModelParams reference;
  control::ShapeParams shape;
  ProximityLayout layout = PaperProximityLayout(0.15);
};

struct OperatingPoint {
  double corridor_half_width_m = 0.35;   // W
  std::optional<double> wall_ahead_m;    // D; empty = no wall ahead
  double speed_mps = 0.5;                // ν0
};

using WallState = Eigen::Matrix<double, 5, 1>;  // [φ_s, φ̇_s, x_s, y_s, ẏ_s]

enum class DistanceModel {
  kEq13,     // the paper's closed-form distances (valid for the front-corner layout only)
  kRayCast,  // exact ray casts from the configured sensor mounts
};

// Sensor-to-wall distances d_0..d_3 at lateral offset x_s, forward offset y_s, heading φ_s.
// +inf where a beam hits no wall (or points away from all walls).
std::array<double, 4> Eq13Distances(double half_track_m, const OperatingPoint& op, double x_s,
                                    double y_s, double phi_s);
std::array<double, 4> RayCastDistances(const ProximityLayout& layout, double half_track_m,
                                       const OperatingPoint& op, double x_s, double y_s,
                                       double phi_s);

// ż of the nonlinear wall model.
WallState WallModelDerivatives(const StabilityParams& params, const OperatingPoint& op,
                               const WallState& z, DistanceModel model);

// Finite-difference Jacobian ∂ż/∂z at z = 0 (central differences; one-sided towards approaching
// for ẏ, where min(ḋ, 0) is not differentiable).
Eigen::Matrix<double, 5, 5> WallModelJacobian(const StabilityParams& params,
                                              const OperatingPoint& op, DistanceModel model);

}  // namespace swarmcare::stability
