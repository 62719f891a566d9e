// An interFoam case of the spherical tank, written from the run's tank and liquid and the
// replayed motion. What Debian's OpenFOAM v1912 can and cannot do, which shapes the mesh and the
// numerics below: docs/cfd.md, "What Debian's OpenFOAM v1912 can do here".
//
// Mesh: a blockMesh cube of `cells_across` cells cut to the sphere by snappyHexMesh's
// castellation stage only (no snapping: body-fitted sphere meshes crash this build), in body
// axes about the tank centre. Motion: solidBody tabulated6DoFMotion, the table of the tank pose in
// the CFD frame (tank_motion.h) every `table_step`, g = 0. Liquid: the run's density, viscosity
// and surface tension; gas: rho 1 kg/m^3, nu 1.5e-5 m^2/s. Walls: movingWallVelocity,
// fixedFluxPressure, zeroGradient alpha. Outputs each step: the `forces` function object on
// the wall (global axes, moments about the CFD origin) and the liquid volume; the mid-plane
// slice's volume fraction every `sample_interval` (probes that follow the moving cells).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "sloshdock/cfd/tank_motion.h"

namespace sloshdock::cfd {

enum class CfdMesh { kCoarse, kFine };
CfdMesh ParseCfdMesh(const std::string& field, const std::string& text);
const char* ToString(CfdMesh mesh);

struct CfdCaseSpec {
  CfdMesh mesh = CfdMesh::kCoarse;
  double radius = 0.5;                  // tank radius R [m]
  double fill = 0.5;                    // liquid volume / tank volume [-]
  double liquid_density = 900.0;        // [kg/m^3]
  double liquid_viscosity = 0.1;        // dynamic [Pa s]
  double surface_tension = 0.03;        // [N/m]
  double gas_density = 1.0;             // [kg/m^3]
  double gas_kinematic_viscosity = 1.5e-5;  // [m^2/s]
  double duration = 0.0;                // simulated time [s] (CFD time 0 = the replay's start)
  double max_delta_t = 0.1;             // [s]; Courant number 0.5 limits it further
  double table_step = 0.1;              // motion table spacing [s]
  double checkpoint_interval = 20.0;    // full fields written (restart points) [s]
  double sample_interval = 1.0;         // slice samples [s]
  // Initial liquid: at rest, flat surface, on the side of this unit direction [-, body].
  Eigen::Vector3d liquid_direction_body = Eigen::Vector3d(-1.0, 0.0, 0.0);
};

// Cells across the background cube for a mesh choice (odd, so a cell layer is centred on each
// mid-plane) and the cube's half-width [m].
int CellsAcross(CfdMesh mesh);
double BackgroundHalfWidth(const CfdCaseSpec& spec);
double CellSize(const CfdCaseSpec& spec);

// Step 1: the dictionaries, the 0/ fields with a uniform alpha and the motion table.
void WriteCaseFiles(const std::string& case_dir, const CfdCaseSpec& spec, const TankMotion& motion);

// Step 2 (after blockMesh, snappyHexMesh and writeCellCentres): the initial volume fraction of
// each cell for a flat surface normal to the liquid direction holding fill x (4/3) pi R^3 of
// liquid (the true sphere's volume, so the liquid mass is the simulator's), and the slice probes.
// Returns the liquid volume set [m^3]. Throws InputError when the mesh cannot hold it.
double WriteInitialLiquid(const std::string& case_dir, const CfdCaseSpec& spec,
                          const std::vector<Eigen::Vector3d>& cell_centres);

// Rewrites system/controlDict with the slice probes at `probes` [m, CFD frame] (where the slice
// cells are at the solver's start time).
void WriteControlDict(const std::string& case_dir, const CfdCaseSpec& spec,
                      const std::vector<Eigen::Vector3d>& probes);

// Mid-plane slice (body z = 0): the cells whose centres lie in the layer at z = 0, in cell order.
std::vector<int> SliceCells(const CfdCaseSpec& spec, const std::vector<Eigen::Vector3d>& cell_centres);

// Volume fraction of a cube (centre c, side h) on the side d . x > offset of a plane [-],
// by 8^3 sub-cell samples near the plane.
double CubeFractionBeyondPlane(const Eigen::Vector3d& centre, double side,
                               const Eigen::Vector3d& direction, double offset);

}  // namespace sloshdock::cfd
