// The shipped models by method name, as `dock --method`, `eval --methods` and the Python module's
// sloshdock.dock(method=...) name them.
#pragma once

#include <string>

namespace sloshdock::eval {

// The policy file of docking method `method`: "" for mpc (the MPC-only controller, no file),
// else <models_dir>/docking/<method>/policy.pt (models_dir "" = ShippedDataDirectory()/models).
// Throws InputError starting with `field` ("option '--method'") when that file does not exist.
std::string DockingMethodPolicyPath(const std::string& field, const std::string& method,
                                    const std::string& models_dir);

}  // namespace sloshdock::eval
