// Generalised advantage estimation (paper eq. 9) and the bootstrap rule for episode ends.
//
// Layout: time-major arrays of T steps x N env copies, index t * N + n.
// `episode_ended[t, n]` is 1 when copy n's episode ended at step t (terminated or truncated):
// the next stored observation then belongs to a new episode, so nothing flows back across it.
// A truncated step must already carry its bootstrap in the reward (AddTruncationBootstrap):
// the cut-off episode still had a future, worth gamma V(final observation).
#pragma once

#include <cstdint>

namespace sloshdock::rl {

// The one-step target of Gymnasium's end semantics: r + gamma * next_value, with next_value
// counted only when the episode did not terminate (a truncated step bootstraps from the value
// of its final observation).
inline double BootstrapTarget(double reward, double next_value, bool terminated, double gamma) {
  return reward + (terminated ? 0.0 : gamma * next_value);
}

// reward += gamma * final_value for a step that was truncated but not terminated.
inline double AddTruncationBootstrap(double reward, double final_value, bool terminated,
                                     bool truncated, double gamma) {
  return (truncated && !terminated) ? reward + gamma * final_value : reward;
}

// delta_t = r_t + gamma V(s_{t+1}) (1 - ended_t) - V(s_t);
// A_t = delta_t + gamma lambda (1 - ended_t) A_{t+1}; returns_t = A_t + V(s_t).
// `last_values[n]` is V of the observation after the last step of copy n.
void ComputeGae(int steps, int envs, const float* rewards, const float* values,
                const std::uint8_t* episode_ended, const float* last_values, double gamma,
                double lambda, float* advantages, float* returns);

}  // namespace sloshdock::rl
