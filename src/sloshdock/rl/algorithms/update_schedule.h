// How many gradient steps an off-policy learner (SAC) makes after a vector step of the
// environment: `updates_per_step` per environment step, which may be a fraction (at 0.25, a run
// of num_envs 4 makes one gradient step per vector step and sees four times the environment
// steps in the same wall time). The count is a function of the step counter alone, so a resumed
// run makes exactly the gradient steps of an uninterrupted one; torch-free.
#pragma once

#include <cstdint>

namespace sloshdock::rl {

// The gradient steps due when the environment step counter moves from `previous_steps` to
// `steps`: floor(u * steps) - floor(u * previous_steps) for u = updates_per_step (> 0). An
// integer u gives u * (steps - previous_steps), exactly.
std::int64_t UpdatesDue(double updates_per_step, std::int64_t previous_steps, std::int64_t steps);

}  // namespace sloshdock::rl
