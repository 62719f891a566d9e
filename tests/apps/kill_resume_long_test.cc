// Killed runs resume to the same bytes: 10 kill-and-resume chains per program (kill_resume_check.h:
// what a chain is, what is compared and what is left out).
#include "kill_resume_check.h"

namespace {

constexpr int kChains = 10;  // two kills each: 20 kills per program

class KillResumeLong : public KillResume {};

TEST_F(KillResumeLong, EvalResumesToTheUninterruptedFiles) { Check(EvalProgram(), kChains); }

TEST_F(KillResumeLong, PpoTrainingResumesToTheUninterruptedFiles) {
  Check(TrainProgram("ppo", dir_), kChains);
}

TEST_F(KillResumeLong, SacTrainingResumesToTheUninterruptedFiles) {
  Check(TrainProgram("sac", dir_), kChains);
}

TEST_F(KillResumeLong, CfdReplayResumesToTheUninterruptedFiles) {
  if (!OpenFoamInstalled()) GTEST_SKIP() << "OpenFOAM is not installed (bash scripts/setup --with-cfd): skipped";
  Check(CfdReplayProgram(dir_), kChains);
}

}  // namespace
