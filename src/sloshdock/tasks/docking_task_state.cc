// The docking task's state archive (Task::SaveState / LoadState): everything a mid-episode
// task needs to go on bit-identically, in a fixed order.
#include "sloshdock/common/error.h"
#include "sloshdock/common/state_archive.h"
#include "sloshdock/tasks/docking_task.h"

namespace sloshdock::tasks {

namespace {
constexpr char kStateTagPrefix[] = "docking-task-state:";
}

std::string DockingTask::SaveState() const {
  StateWriter out(std::string(kStateTagPrefix) + name());
  out.String(rng_.SaveState());
  out.Value(fill_);
  if (RandomizesSlosh(spec_)) out.Matrix(slosh_scales_);
  episode_->SaveMotion(&out);
  maps_->SaveActions(&out);
  out.Value(elapsed_steps_);
  out.Value(episode_running_);
  episode_->SaveJudge(&out);
  maps_->SaveGuidance(&out);
  // The navigation errors only when configured (the format of every other task is unchanged).
  episode_->SaveNavigation(&out);
  episode_->SaveFdir(&out);
  return out.bytes();
}

void DockingTask::LoadState(const std::string& bytes) {
  // Load into a fresh task and move it in, so that a bad string leaves this one unchanged.
  DockingTask loaded(spec_);
  StateReader in(bytes, std::string(kStateTagPrefix) + name());
  Rng rng(0);
  try {
    rng.LoadState(in.String("random generator"));
  } catch (const InputError&) {
    in.Fail("bad random generator state");
  }
  const double fill = in.Value<double>("fill");
  if (!(fill > 0.0 && fill < 1.0)) in.Fail("fill out of range");
  Eigen::Vector3d scales = Eigen::Vector3d::Ones();
  if (RandomizesSlosh(spec_)) {
    in.Matrix("slosh scales", &scales);
    if (!(scales.minCoeff() > 0.0 && scales.maxCoeff() < 1e3)) in.Fail("slosh scales out of range");
  }
  loaded.BuildForFill(fill, scales);
  loaded.rng_ = rng;
  loaded.episode_->LoadMotion(&in);
  loaded.maps_->LoadActions(&in);
  loaded.elapsed_steps_ = in.Value<int>("step count");
  loaded.episode_running_ = in.Value<bool>("running");
  loaded.episode_->LoadJudge(&in);
  loaded.maps_->LoadGuidance(&in);
  loaded.episode_->LoadNavigation(&in);
  loaded.episode_->LoadFdir(&in);
  in.Finish();
  *this = std::move(loaded);
}

std::unique_ptr<Task> DockingTask::Clone() const {
  auto copy = std::make_unique<DockingTask>(spec_);
  copy->LoadState(SaveState());
  copy->training_progress_ = training_progress_;
  return copy;
}

}  // namespace sloshdock::tasks
