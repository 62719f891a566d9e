// Running OpenFOAM's programs (Debian package `openfoam`, ESI v1912) on a case folder: they are
// separate processes, found on PATH or in /usr/bin, with WM_PROJECT_DIR set to the package's data
// folder (docs/cfd.md, "What Debian's OpenFOAM v1912 can do here"). OpenFOAM is optional at run
// time; nothing is linked.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace sloshdock::cfd {

// True when interFoam, blockMesh, snappyHexMesh and postProcess can be run.
bool OpenFoamAvailable();
// Throws InputError saying how to install OpenFOAM when it is not available.
void RequireOpenFoam();
// The one-line advice of the error above.
const char* OpenFoamInstallHint();

// Progress of a running solver: the latest simulated time [s] found in its log.
using SolverProgress = std::function<void(double simulated_time)>;

// Runs `program args...` in `case_dir`, stdout and stderr to `log_path`. When `progress` is
// given, the log's "Time = t" lines are reported while it runs (polled twice a second). Throws
// InputError "<what> failed (exit status N ...); last lines of LOG: a | b | c" when the program
// does not exit with 0 or its log holds "FOAM FATAL" or a floating-point exception.
void RunOpenFoam(const std::string& program, const std::vector<std::string>& args,
                 const std::string& case_dir, const std::string& log_path, const std::string& what,
                 const SolverProgress& progress = nullptr);

// The last `count` non-empty lines of a text file, joined with " | " (for one-line errors).
std::string LastLogLines(const std::string& path, int count);

}  // namespace sloshdock::cfd
