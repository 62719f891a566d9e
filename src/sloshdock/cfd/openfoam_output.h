// Reading what an interFoam run of openfoam_case.h wrote: cell centres, the wall loads, the
// liquid volume and the slice samples. Function-object files of a restarted run come in one
// folder per start time (postProcessing/<object>/<start>/); they are merged so that each time
// is taken from the latest start before it.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace sloshdock::cfd {

// Cell centres of `field_path` (a volVectorField C written by postProcess -func
// writeCellCentres). Throws InputError naming the file when it is missing or malformed.
std::vector<Eigen::Vector3d> ReadCellCentres(const std::string& field_path);

struct WallLoadSample {
  double time = 0.0;                                  // CFD time [s]
  Eigen::Vector3d force = Eigen::Vector3d::Zero();    // liquid + gas on the wall [N, CFD frame]
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();   // about the CFD origin [N m, CFD frame]
};
std::vector<WallLoadSample> ReadWallLoads(const std::string& case_dir);

struct TimeValue {
  double time = 0.0;
  double value = 0.0;
};
// The liquid volume integral of alpha [m^3] at each step.
std::vector<TimeValue> ReadLiquidVolume(const std::string& case_dir);

// The slice probes: one row of values (one per probe) per sample time.
struct SliceSamples {
  std::vector<double> times;
  std::vector<std::vector<double>> alpha;
};
SliceSamples ReadSliceSamples(const std::string& case_dir);

// The name of the folder of a written time (as OpenFOAM spelled it).
std::string WrittenTimeFolder(const std::string& case_dir, double time);

}  // namespace sloshdock::cfd
