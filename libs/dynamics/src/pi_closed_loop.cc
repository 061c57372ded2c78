#include "swarmcare/dynamics/pi_closed_loop.h"

namespace swarmcare::dynamics {

PiClosedLoop PiClosedLoopA9(const BodyParams& p, const PiGains& g) {
  const double M = p.mass_kg, I = p.inertia_kgm2, L = p.half_track_m, R = p.wheel_radius_m;
  const double J = p.motor_inertia_kgm2, C = p.motor_damping_nms_per_rad;
  const double Kp = g.kp_nms_per_rad, KI = g.ki_nm_per_rad;
  const double m_eff = M * R * R + 2.0 * J;
  const double i_eff = I * R * R + 2.0 * J * L * L;
  // A.10
  const double a1 = 2.0 / m_eff * (C + Kp);
  const double a2 = 2.0 * L * L / i_eff * (C + Kp);
  const double a3 = R / m_eff * KI;
  const double a4 = R * L / i_eff * KI;
  const double a5 = 1.0 / R;
  const double a6 = L / R;
  const double b1 = 2.0 / m_eff * Kp;
  const double b2 = 2.0 * L * L / i_eff * Kp;
  PiClosedLoop m;
  m.A << -a1, 0.0, a3, a3,  //
      0.0, -a2, a4, -a4,    //
      -a5, -a6, 0.0, 0.0,   //
      -a5, a6, 0.0, 0.0;
  m.B << b1, 0.0,  //
      0.0, b2,     //
      a5, a6,      //
      a5, -a6;
  return m;
}

}  // namespace swarmcare::dynamics
