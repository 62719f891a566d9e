// Killed runs resume to the same bytes, CI-sized: 3 kill-and-resume chains per program
// (kill_resume_check.h: what a chain is, what is compared and what is left out).
#include "kill_resume_check.h"

namespace {

constexpr int kChains = 3;  // two kills each: 6 kills per program

TEST_F(KillResume, EvalResumesToTheUninterruptedFiles) {
  SLOSHDOCK_SKIP_WITHOUT_RL();
  Check(EvalProgram(), kChains);
}

TEST_F(KillResume, PpoTrainingResumesToTheUninterruptedFiles) {
  SLOSHDOCK_SKIP_WITHOUT_RL();
  Check(TrainProgram("ppo", dir_), kChains);
}

TEST_F(KillResume, SacTrainingResumesToTheUninterruptedFiles) {
  SLOSHDOCK_SKIP_WITHOUT_RL();
  Check(TrainProgram("sac", dir_), kChains);
}

TEST_F(KillResume, CfdReplayResumesToTheUninterruptedFiles) {
  if (!OpenFoamInstalled()) GTEST_SKIP() << "OpenFOAM is not installed (bash scripts/setup --with-cfd): skipped";
  Check(CfdReplayProgram(dir_), kChains);
}

}  // namespace
