#include "sloshdock/rl/buffers/gae.h"

namespace sloshdock::rl {

void ComputeGae(int steps, int envs, const float* rewards, const float* values,
                const std::uint8_t* episode_ended, const float* last_values, double gamma,
                double lambda, float* advantages, float* returns) {
  for (int n = 0; n < envs; ++n) {
    double next_advantage = 0.0;
    double next_value = last_values[n];
    // Backwards in time: each step's advantage folds in the discounted advantage after it.
    for (int t = steps - 1; t >= 0; --t) {
      const int i = t * envs + n;
      const double continues = episode_ended[i] ? 0.0 : 1.0;
      const double delta = rewards[i] + gamma * next_value * continues - values[i];
      const double advantage = delta + gamma * lambda * continues * next_advantage;
      advantages[i] = static_cast<float>(advantage);
      returns[i] = static_cast<float>(advantage + values[i]);
      next_advantage = advantage;
      next_value = values[i];
    }
  }
}

}  // namespace sloshdock::rl
