// Classical fourth-order Runge-Kutta step with a fixed step size.
// State must support State + State and double * State (e.g. an Eigen vector or PlantState).
#pragma once

namespace swarmcare::dynamics {

template <class State, class Derivative>
State Rk4Step(const State& state, double dt_s, Derivative&& derivative) {
  const State k1 = derivative(state);
  const State k2 = derivative(state + (0.5 * dt_s) * k1);
  const State k3 = derivative(state + (0.5 * dt_s) * k2);
  const State k4 = derivative(state + dt_s * k3);
  return state + (dt_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace swarmcare::dynamics
