// Exact discretisation of a first-order Gauss-Markov process dg = -g/tau dt + q dW with
// stationary std sigma: over a step dt, g(t + dt) = phi g(t) + w with phi = exp(-dt/tau) and
// var(w) = sigma^2 (1 - phi^2). The stationary variance is then preserved step by step, whatever
// dt, which an Euler step (phi = 1 - dt/tau, var 2 sigma^2 dt/tau) does not.
#pragma once

#include <cmath>

namespace asv_map_anchoring {

struct GaussMarkovStep {
  double phi = 1.0;               // [-] exp(-dt/tau)
  double process_variance = 0.0;  // [m^2] sigma^2 (1 - phi^2)
};

inline GaussMarkovStep gaussMarkovStep(double dt_s, double tau_s, double stationary_std_m) {
  GaussMarkovStep s;
  s.phi = std::exp(-dt_s / tau_s);
  // -expm1(-2 dt/tau) = 1 - phi^2 without cancellation for dt << tau.
  s.process_variance = stationary_std_m * stationary_std_m * -std::expm1(-2.0 * dt_s / tau_s);
  return s;
}

}  // namespace asv_map_anchoring
