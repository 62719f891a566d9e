// The command tree of the CLI (commands.h), shared by main() and fuzz/fuzz_cli.cc.
#include <CLI/CLI.hpp>

#include "commands.h"

namespace sloshdock::cli {

void RegisterCommands(CLI::App* app) {
  app->description(
      "sloshdock: spacecraft docking with a sloshing fuel tank (coupled 6-DOF simulator, "
      "planar lab platform, MPC and RL controllers)");
  app->require_subcommand(1);
  RegisterSimulateCommand(app);
  RegisterPlanCommand(app);
  RegisterDockCommand(app);
  RegisterEvalCommand(app);
  RegisterReportCommand(app);
  RegisterRunCommand(app);
  RegisterCfdCommand(app);
#if defined(SLOSHDOCK_HAVE_RL)
  RegisterTrainCommand(app);
  RegisterEvalPolicyCommand(app);
  RegisterStabilizeCommand(app);
#endif
}

}  // namespace sloshdock::cli
