#include "sloshdock/eval/shipped_models.h"

#include <filesystem>

#include "sloshdock/common/error.h"
#include "sloshdock/eval/data_paths.h"

namespace sloshdock::eval {

std::string DockingMethodPolicyPath(const std::string& field, const std::string& method,
                                    const std::string& models_dir) {
  if (method == "mpc") return "";
  const std::string models = models_dir.empty() ? ShippedDataDirectory() + "/models" : models_dir;
  const std::string policy = models + "/docking/" + method + "/policy.pt";
  if (!std::filesystem::exists(policy)) {
    throw InputError(field + " = '" + method + "': no model file '" + policy +
                     "' (allowed: mpc and the folders of " + models + "/docking/ holding a policy.pt)");
  }
  return policy;
}

}  // namespace sloshdock::eval
