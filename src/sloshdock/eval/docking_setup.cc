#include "sloshdock/eval/docking_setup.h"

#include <filesystem>

#include "sloshdock/eval/data_paths.h"
#include "sloshdock/dynamics/slosh/sphere_pendulum_table.h"

namespace sloshdock::eval {

DockingSetup LoadDockingSetup(const std::string& path, std::optional<double> fill) {
  const ConfigNode root = path.empty() ? ConfigNode::Parse(BuiltInMpcDockingYaml(), kBuiltInMpcDockingName)
                                       : ConfigNode::LoadFile(path);
  // A relative tank.slosh_table is taken from the config file's folder.
  const std::string folder =
      path.empty() ? std::string() : std::filesystem::path(path).parent_path().string();
  return ReadDockingSetup(root, folder, fill);
}

DockingSetup ReadDockingSetup(const ConfigNode& root, const std::string& folder, std::optional<double> fill) {
  DockingSetup setup;
  // Docking flies the CFD-calibrated pendulum unless the config names another table.
  setup.tanker.slosh.table_path = dynamics::kCfdTableName;
  std::string vehicle = "tanker";
  root.ReadChoice("vehicle", {"tanker"}, &vehicle);
  dynamics::ReadTankerSpec(root, &setup.tanker, folder);
  if (fill) setup.tanker.slosh.fill = *fill;
  dynamics::ReadDockingScenarioSpec(root, &setup.scenario);
  mpc::ReadMpcSpec(root, &setup.mpc);
  mpc::ReadAttitudeTrackerSpec(root, &setup.attitude);
  setup.has_initial_state = root.Has("initial_state");
  dynamics::ReadTankerInitialState(root, &setup.initial_state);
  dynamics::ReadFaultsSpec(root, &setup.faults, folder);
  fdir::ReadThrusterFdirSpec(root, &setup.fdir);
  root.RequireAllKeysUsed();
  return setup;
}

std::string DockingSetupToYaml(const DockingSetup& setup) {
  return "vehicle: tanker\n" + dynamics::TankerSpecToYaml(setup.tanker) +
         dynamics::DockingScenarioSpecToYaml(setup.scenario) +
         mpc::MpcSpecToYaml(setup.mpc, setup.attitude) +
         (dynamics::AnyFault(setup.faults) ? dynamics::FaultsSpecToYaml(setup.faults) : std::string()) +
         fdir::ThrusterFdirSpecToYamlUnlessDefault(setup.fdir);
}

}  // namespace sloshdock::eval
