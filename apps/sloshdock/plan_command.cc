// `sloshdock plan`: one MPC docking plan from an initial state (trajectory CSV and a JSON
// summary with the solver's status, iterations and time).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "sloshdock/eval/data_paths.h"
#include "sloshdock/eval/docking_setup.h"
#include "sloshdock/common/error.h"
#include "sloshdock/common/file_io.h"
#include "sloshdock/dynamics/tanker/tanker_model.h"
#include "sloshdock/mpc/docking/mpc_planner.h"

namespace sloshdock::cli {

namespace {

struct PlanOptions {
  std::string config_path;  // "" = the built-in configs/mpc_docking.yaml
  std::string out_dir = "out/plan";
};

void RunPlan(const PlanOptions& options) {
  const DockingSetup setup = LoadDockingSetup(options.config_path, std::nullopt);
  const dynamics::TankerModel model = dynamics::BuildTankerModel(setup.tanker);
  mpc::MpcPlanner planner(setup.mpc, setup.scenario, model.total_mass, model.orbit.mean_motion);
  mpc::Vector6 s0;
  s0 << setup.initial_state.r_rsw, setup.initial_state.v_rsw;
  // A start outside the constraints is planned from (the rows are soft), and said so.
  const dynamics::DockingViolation start_violation =
      dynamics::ComputeDockingViolation(setup.scenario, setup.initial_state);
  if (start_violation.Max() > 0.0) {
    std::fprintf(stderr,
                 "plan: warning: the initial state violates the scenario constraints (zone %.3g m, "
                 "keep-out %.3g m, speed %.3g m/s); the plan recovers through slack\n",
                 start_violation.zone, start_violation.keep_out, start_violation.speed);
  }
  const mpc::QpResult& result = planner.Plan(0.0, s0);
  const mpc::MpcPlan& plan = planner.plan();
  CreateDirectories(options.out_dir);

  // Trajectory: one row per stage; the last stage has no force.
  std::string csv = "stage,time,x_rsw,y_rsw,z_rsw,vx_rsw,vy_rsw,vz_rsw,fx_rsw,fy_rsw,fz_rsw\n";
  for (std::size_t k = 0; k < plan.states.size(); ++k) {
    const mpc::Vector6& s = plan.states[k];
    const Eigen::Vector3d f = k < plan.forces.size() ? plan.forces[k] : Eigen::Vector3d::Zero();
    csv += fmt::format("{},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g}\n",
                       k, plan.start_time + k * plan.stage_dt, s(0), s(1), s(2), s(3), s(4), s(5),
                       f(0), f(1), f(2));
  }
  double hard_violation = 0.0, soft_violation = 0.0;
  if (plan.valid) {
    mpc::DockingQpSolution solution;
    solution.Resize(planner.last_qp());
    solution.x = plan.states;
    solution.u = plan.forces;
    mpc::OcpQpViolation(planner.last_qp(), solution, &hard_violation, &soft_violation);
  }
  nlohmann::json summary;
  summary["config"] = options.config_path.empty() ? kBuiltInMpcDockingName : options.config_path;
  summary["status"] = mpc::ToString(result.status);
  summary["message"] = result.message;
  summary["solver"] = mpc::ToString(setup.mpc.backend);
  summary["iterations"] = result.iterations;
  summary["qp_solves"] = planner.stats().qp_solves;
  summary["total_iterations"] = planner.stats().total_iterations;
  summary["solve_time_s"] = result.solve_time_s;
  summary["total_solve_time_s"] = planner.stats().total_solve_time_s;
  summary["objective"] = result.objective;
  summary["primal_residual"] = result.primal_residual;
  summary["dual_residual"] = result.dual_residual;
  summary["max_slack"] = result.max_slack;
  summary["soft_constraint_violation"] = soft_violation;
  summary["hard_constraint_violation"] = hard_violation;
  summary["initial_state_violation"] = {{"zone_m", start_violation.zone},
                                        {"keep_out_m", start_violation.keep_out},
                                        {"speed_m_s", start_violation.speed}};
  summary["horizon"] = setup.mpc.horizon;
  summary["stage_dt_s"] = setup.mpc.stage_dt;
  WriteFileAtomically(options.out_dir + "/plan.csv", csv);
  WriteFileAtomically(options.out_dir + "/summary.json", summary.dump(2) + "\n");
  WriteFileAtomically(options.out_dir + "/resolved_config.yaml", DockingSetupToYaml(setup));
  std::printf("plan: %s after %d QP solves (%ld iterations, %.3f ms), objective %.6g, max slack %.3g\n",
              mpc::ToString(result.status), planner.stats().qp_solves, planner.stats().total_iterations,
              1e3 * planner.stats().total_solve_time_s, result.objective, result.max_slack);
  std::printf("  wrote %s/{plan.csv,summary.json,resolved_config.yaml}\n", options.out_dir.c_str());
  if (!plan.valid) {
    throw InputError("no plan: the QP ended with status " + std::string(mpc::ToString(result.status)) +
                     (result.message.empty() ? "" : " (" + result.message + ")"));
  }
}

}  // namespace

void RegisterPlanCommand(CLI::App* app) {
  auto options = std::make_shared<PlanOptions>();
  CLI::App* command = app->add_subcommand(
      "plan", "One MPC docking plan from the config's initial_state: plan.csv (stage states and "
              "forces), summary.json (status, iterations, time, objective, slack)");
  command->add_option("--config", options->config_path,
                      "YAML config with an initial_state (default: the built-in copy of "
                      "configs/mpc_docking.yaml)");
  command->add_option("--out", options->out_dir, "output folder")->capture_default_str();
  command->callback([options]() { RunPlan(*options); });
}

}  // namespace sloshdock::cli
