#include "sloshdock/cfd/openfoam_case.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iterator>

#include "sloshdock/common/error.h"
#include "sloshdock/common/file_io.h"

namespace sloshdock::cfd {

namespace fs = std::filesystem;

CfdMesh ParseCfdMesh(const std::string& field, const std::string& text) {
  if (text == "coarse") return CfdMesh::kCoarse;
  if (text == "fine") return CfdMesh::kFine;
  throw InputError("option '" + field + "' = '" + text + "' is not allowed: allowed coarse, fine");
}

const char* ToString(CfdMesh mesh) { return mesh == CfdMesh::kCoarse ? "coarse" : "fine"; }

int CellsAcross(CfdMesh mesh) { return mesh == CfdMesh::kCoarse ? 25 : 49; }

double BackgroundHalfWidth(const CfdCaseSpec& spec) {
  // One cell of margin around the sphere.
  const int n = CellsAcross(spec.mesh);
  return spec.radius * n / (n - 2.0);
}

double CellSize(const CfdCaseSpec& spec) { return 2.0 * BackgroundHalfWidth(spec) / CellsAcross(spec.mesh); }

namespace {

std::string Header(const std::string& cls, const std::string& object) {
  return fmt::format(
      "/* written by sloshdock cfd replay */\nFoamFile\n{{\n    version 2.0;\n    format ascii;\n"
      "    class {};\n    object {};\n}}\n\n",
      cls, object);
}

std::string Vec(const Eigen::Vector3d& v) { return fmt::format("({:.10g} {:.10g} {:.10g})", v.x(), v.y(), v.z()); }

void Write(const std::string& case_dir, const std::string& name, const std::string& text) {
  WriteFileAtomically(case_dir + "/" + name, text);
}

// The run's control: steps, restart points, and the wall loads, liquid volume and slice probes.
std::string ControlDictText(const CfdCaseSpec& spec, const std::vector<Eigen::Vector3d>& probes) {
  std::string text = Header("dictionary", "controlDict");
  text += fmt::format(
      "application interFoam;\nstartFrom latestTime;\nstartTime 0;\nstopAt endTime;\n"
      "endTime {:.10g};\ndeltaT {:.10g};\nwriteControl adjustableRunTime;\nwriteInterval {:.10g};\n"
      "purgeWrite 2;\nwriteFormat binary;\nwritePrecision 12;\nwriteCompression off;\n"
      "timeFormat general;\ntimePrecision 10;\nrunTimeModifiable no;\nadjustTimeStep yes;\n"
      "maxCo 0.5;\nmaxAlphaCo 0.5;\nmaxDeltaT {:.10g};\n\n",
      spec.duration, std::min(0.01, spec.max_delta_t), spec.checkpoint_interval, spec.max_delta_t);
  text += fmt::format(
      "functions\n{{\n"
      "    wallLoads\n    {{\n        type forces;\n        libs (forces);\n        writeControl timeStep;\n"
      "        writeInterval 1;\n        patches (tank);\n        rho rho;\n        rhoInf {:.10g};\n"
      "        CofR (0 0 0);\n        log false;\n    }}\n"
      "    liquid\n    {{\n        type volFieldValue;\n        libs (fieldFunctionObjects);\n"
      "        fields (alpha.water);\n        operation volIntegrate;\n        regionType all;\n"
      "        writeFields false;\n        log false;\n        writeControl timeStep;\n"
      "        writeInterval 1;\n    }}\n",
      spec.liquid_density);
  if (!probes.empty()) {
    text += fmt::format(
        "    slice\n    {{\n        type probes;\n        libs (sampling);\n"
        "        writeControl adjustableRunTime;\n        writeInterval {:.10g};\n"
        "        fixedLocations false;\n        interpolationScheme cell;\n        fields (alpha.water);\n"
        "        probeLocations\n        (\n",
        spec.sample_interval);
    for (const Eigen::Vector3d& p : probes) text += "            " + Vec(p) + "\n";
    text += "        );\n    }\n";
  }
  text += "}\n";
  return text;
}

}  // namespace

void WriteControlDict(const std::string& case_dir, const CfdCaseSpec& spec,
                      const std::vector<Eigen::Vector3d>& probes) {
  Write(case_dir, "system/controlDict", ControlDictText(spec, probes));
}

void WriteCaseFiles(const std::string& case_dir, const CfdCaseSpec& spec, const TankMotion& motion) {
  CreateDirectories(case_dir + "/system");
  CreateDirectories(case_dir + "/constant");
  CreateDirectories(case_dir + "/0");
  const double half = BackgroundHalfWidth(spec);
  const int n = CellsAcross(spec.mesh);
  const double h = CellSize(spec);

  // Mesh: the background cube, and its castellation to the sphere.
  std::string block = Header("dictionary", "blockMeshDict");
  block += "convertToMeters 1;\nvertices\n(\n";
  for (int k : {-1, 1}) {
    for (const auto& [i, j] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
      block += "    " + Vec(Eigen::Vector3d(i * half, j * half, k * half)) + "\n";
    }
  }
  block += fmt::format(
      ");\nblocks ( hex (0 1 2 3 4 5 6 7) ({0} {0} {0}) simpleGrading (1 1 1) );\n"
      "boundary ( box {{ type wall; faces ( (0 3 2 1) (4 5 6 7) (0 1 5 4) (2 3 7 6) (0 4 7 3) "
      "(1 2 6 5) ); }} );\n",
      n);
  Write(case_dir, "system/blockMeshDict", block);

  std::string snappy = Header("dictionary", "snappyHexMeshDict");
  snappy += fmt::format(
      "castellatedMesh true;\nsnap false;\naddLayers false;\n"
      "geometry {{ tank {{ type searchableSphere; centre (0 0 0); radius {:.10g}; }} }}\n"
      "castellatedMeshControls\n{{\n    maxLocalCells 10000000;\n    maxGlobalCells 20000000;\n"
      "    minRefinementCells 0;\n    maxLoadUnbalance 0.1;\n    nCellsBetweenLevels 1;\n"
      "    features ();\n    refinementSurfaces {{ tank {{ level (0 0); patchInfo {{ type wall; }} }} }}\n"
      "    resolveFeatureAngle 30;\n    refinementRegions {{}}\n    locationInMesh {};\n"
      "    allowFreeStandingZoneFaces true;\n}}\n"
      "snapControls {{ nSmoothPatch 3; tolerance 2.0; nSolveIter 30; nRelaxIter 5; }}\n"
      "addLayersControls {{ relativeSizes true; layers {{}}; expansionRatio 1; finalLayerThickness 0.3;"
      " minThickness 0.1; nGrow 0; featureAngle 60; nRelaxIter 3; nSmoothSurfaceNormals 1;"
      " nSmoothNormals 3; nSmoothThickness 10; maxFaceThicknessRatio 0.5;"
      " maxThicknessToMedialRatio 0.3; minMedialAxisAngle 90; nBufferCellsNoExtrude 0; nLayerIter 50; }}\n"
      "meshQualityControls {{ maxNonOrtho 65; maxBoundarySkewness 20; maxInternalSkewness 4;"
      " maxConcave 80; minVol 1e-13; minTetQuality 1e-30; minArea -1; minTwist 0.02;"
      " minDeterminant 0.001; minFaceWeight 0.05; minVolRatio 0.01; minTriangleTwist -1;"
      " nSmoothScale 4; errorReduction 0.75; }}\nmergeTolerance 1e-6;\n",
      spec.radius, Vec(Eigen::Vector3d(0.11 * h, 0.23 * h, 0.37 * h)));
  Write(case_dir, "system/snappyHexMeshDict", snappy);

  // Numerics (docs/cfd.md, "What Debian's OpenFOAM v1912 can do here": PIMPLE, 1 outer and 2
  // pressure correctors, no momentum predictor, semi-implicit MULES). The pressure level is pinned
  // at a cell, not a point: the mesh moves and a point in global axes would leave it.
  Write(case_dir, "system/fvSchemes",
        Header("dictionary", "fvSchemes") +
            "ddtSchemes { default Euler; }\ngradSchemes { default Gauss linear; }\n"
            "divSchemes\n{\n    div(rhoPhi,U) Gauss vanLeerV;\n    div(phi,alpha) Gauss vanLeer;\n"
            "    div(phirb,alpha) Gauss vanLeer;\n    div(((rho*nuEff)*dev2(T(grad(U))))) Gauss linear;\n}\n"
            "laplacianSchemes { default Gauss linear corrected; }\n"
            "interpolationSchemes { default linear; }\nsnGradSchemes { default corrected; }\n");
  Write(case_dir, "system/fvSolution",
        Header("dictionary", "fvSolution") +
            "solvers\n{\n"
            "    \"alpha.water.*\" { nAlphaCorr 1; nAlphaSubCycles 1; cAlpha 1; MULESCorr yes;"
            " nLimiterIter 3; solver smoothSolver; smoother symGaussSeidel; tolerance 1e-8; relTol 0; }\n"
            "    \"pcorr.*\" { solver PCG; preconditioner DIC; tolerance 1e-5; relTol 0; }\n"
            "    p_rgh { solver PCG; preconditioner DIC; tolerance 1e-7; relTol 0.01; }\n"
            "    p_rghFinal { solver PCG; preconditioner DIC; tolerance 1e-8; relTol 0; }\n"
            "    \"U.*\" { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-6; relTol 0; }\n}\n"
            "PIMPLE\n{\n    momentumPredictor no;\n    nOuterCorrectors 1;\n    nCorrectors 2;\n"
            "    nNonOrthogonalCorrectors 0;\n    correctPhi no;\n    pRefCell 0;\n    pRefValue 0;\n}\n");
  // (ASCII while the case is built: the cell centres are read back as text.)
  std::string control = ControlDictText(spec, {});
  control.replace(control.find("writeFormat binary"), 18, "writeFormat ascii");
  Write(case_dir, "system/controlDict", control);

  // Physical properties, no gravity (free fall: the motion carries the specific acceleration).
  Write(case_dir, "constant/g",
        Header("uniformDimensionedVectorField", "g") + "dimensions [0 1 -2 0 0 0 0];\nvalue (0 0 0);\n");
  Write(case_dir, "constant/transportProperties",
        Header("dictionary", "transportProperties") +
            fmt::format("phases (water air);\nwater {{ transportModel Newtonian; nu {:.10g}; rho {:.10g}; }}\n"
                        "air {{ transportModel Newtonian; nu {:.10g}; rho {:.10g}; }}\nsigma {:.10g};\n",
                        spec.liquid_viscosity / spec.liquid_density, spec.liquid_density,
                        spec.gas_kinematic_viscosity, spec.gas_density, spec.surface_tension));
  Write(case_dir, "constant/turbulenceProperties",
        Header("dictionary", "turbulenceProperties") + "simulationType laminar;\n");
  Write(case_dir, "constant/dynamicMeshDict",
        Header("dictionary", "dynamicMeshDict") +
            "dynamicFvMesh dynamicMotionSolverFvMesh;\nmotionSolver solidBody;\n"
            "solidBodyMotionFunction tabulated6DoFMotion;\nCofG (0 0 0);\n"
            "timeDataFileName \"<constant>/6DoF.dat\";\n");

  // The motion table: tank-centre translation and Rx Ry Rz angles [deg] of the pose in the CFD
  // frame, from CFD time 0 to a little past the end (the solver may overshoot by a step).
  const double t0 = motion.start_time();
  const int rows = static_cast<int>(std::ceil(spec.duration / spec.table_step - 1e-9));
  const int extra = static_cast<int>(std::ceil(10.0 * spec.max_delta_t / spec.table_step));
  std::string table = fmt::format("{}\n(\n", rows + 1 + extra);
  Eigen::Vector3d angles = Eigen::Vector3d::Zero();
  for (int i = 0; i <= rows + extra; ++i) {
    // Rows past the end lie on the end state's constant-acceleration, constant-rate extension,
    // at the same spacing (the table is spline-interpolated: a row that stopped the tank, or a
    // wider gap, would shake it).
    const double t = std::min(i * spec.table_step, spec.duration);
    const double beyond = i > rows ? (i - rows) * spec.table_step : 0.0;
    const TankKinematics k = motion.At(std::min(t0 + t, motion.end_time()));
    const Eigen::Vector3d position = k.position_cfd + beyond * k.velocity_cfd +
                                     0.5 * beyond * beyond * (k.body_to_cfd * k.accel_body);
    angles = XyzAngles(k.body_to_cfd * RotationExp(beyond * k.w_body), angles);
    table += fmt::format("({:.10g} ({} {}))\n", t + beyond, Vec(position), Vec(angles * 180.0 / M_PI));
  }
  table += ")\n";
  Write(case_dir, "constant/6DoF.dat", table);

  // Fields at rest.
  Write(case_dir, "0/U",
        Header("volVectorField", "U") +
            "dimensions [0 1 -1 0 0 0 0];\ninternalField uniform (0 0 0);\n"
            "boundaryField { tank { type movingWallVelocity; value uniform (0 0 0); } }\n");
  Write(case_dir, "0/p_rgh",
        Header("volScalarField", "p_rgh") +
            "dimensions [1 -1 -2 0 0 0 0];\ninternalField uniform 0;\n"
            "boundaryField { tank { type fixedFluxPressure; value uniform 0; } }\n");
  Write(case_dir, "0/alpha.water",
        Header("volScalarField", "alpha.water") +
            "dimensions [0 0 0 0 0 0 0];\ninternalField uniform 0;\n"
            "boundaryField { tank { type zeroGradient; } }\n");
}

double CubeFractionBeyondPlane(const Eigen::Vector3d& centre, double side,
                               const Eigen::Vector3d& direction, double offset) {
  const double distance = direction.dot(centre) - offset;
  const double reach = 0.5 * side * direction.cwiseAbs().sum();
  if (distance >= reach) return 1.0;
  if (distance <= -reach) return 0.0;
  constexpr int kSamples = 8;
  int inside = 0;
  for (int i = 0; i < kSamples; ++i) {
    for (int j = 0; j < kSamples; ++j) {
      for (int k = 0; k < kSamples; ++k) {
        const Eigen::Vector3d p =
            centre + side * (Eigen::Vector3d(i, j, k) + Eigen::Vector3d::Constant(0.5 - 0.5 * kSamples)) / kSamples;
        inside += direction.dot(p) > offset ? 1 : 0;
      }
    }
  }
  return static_cast<double>(inside) / (kSamples * kSamples * kSamples);
}

std::vector<int> SliceCells(const CfdCaseSpec& spec, const std::vector<Eigen::Vector3d>& cell_centres) {
  const double h = CellSize(spec);
  std::vector<int> cells;
  for (int c = 0; c < static_cast<int>(cell_centres.size()); ++c) {
    if (std::fabs(cell_centres[c].z()) < 0.25 * h) cells.push_back(c);
  }
  return cells;
}

double WriteInitialLiquid(const std::string& case_dir, const CfdCaseSpec& spec,
                          const std::vector<Eigen::Vector3d>& cell_centres) {
  const double h = CellSize(spec);
  const double cell_volume = h * h * h;
  const double target = spec.fill * 4.0 / 3.0 * M_PI * std::pow(spec.radius, 3);
  const double mesh_volume = cell_volume * static_cast<double>(cell_centres.size());
  if (target >= mesh_volume) {
    throw InputError(fmt::format("tank.fill = {:.4g}: the {} mesh holds {:.4g} m^3, less than the "
                                 "liquid's {:.4g} m^3; use --mesh fine or a lower fill",
                                 spec.fill, ToString(spec.mesh), mesh_volume, target));
  }
  // The plane offset that holds the target volume, by bisection (the volume falls with it).
  const Eigen::Vector3d direction = spec.liquid_direction_body.normalized();
  auto volume_beyond = [&](double offset) {
    double v = 0.0;
    for (const Eigen::Vector3d& c : cell_centres) v += CubeFractionBeyondPlane(c, h, direction, offset);
    return v * cell_volume;
  };
  double lo = -2.0 * spec.radius, hi = 2.0 * spec.radius;
  for (int iteration = 0; iteration < 60; ++iteration) {
    const double mid = 0.5 * (lo + hi);
    (volume_beyond(mid) > target ? lo : hi) = mid;
  }
  const double offset = 0.5 * (lo + hi);

  // alpha per cell, scaled by the last sub-sample's rounding so the volume is the target.
  std::vector<double> alpha(cell_centres.size());
  double volume = 0.0;
  for (std::size_t c = 0; c < cell_centres.size(); ++c) {
    alpha[c] = CubeFractionBeyondPlane(cell_centres[c], h, direction, offset);
    volume += alpha[c] * cell_volume;
  }
  const double scale = target / volume;
  std::string text = Header("volScalarField", "alpha.water") + "dimensions [0 0 0 0 0 0 0];\n" +
                     fmt::format("internalField nonuniform List<scalar>\n{}\n(\n", alpha.size());
  volume = 0.0;
  for (double& a : alpha) {
    a = std::min(1.0, a * scale);
    volume += a * cell_volume;
    fmt::format_to(std::back_inserter(text), "{:.12g}\n", a);
  }
  text += ");\nboundaryField { tank { type zeroGradient; } }\n";
  Write(case_dir, "0/alpha.water", text);

  // Probes at the slice cells' centres (they follow their cells as the mesh moves).
  std::vector<Eigen::Vector3d> probes;
  for (int c : SliceCells(spec, cell_centres)) probes.push_back(cell_centres[c]);
  WriteControlDict(case_dir, spec, probes);
  return volume;
}

}  // namespace sloshdock::cfd
