#include "sloshdock/cfd/openfoam_output.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "sloshdock/common/error.h"
#include "sloshdock/common/file_io.h"

namespace sloshdock::cfd {

namespace fs = std::filesystem;

namespace {

// A folder name that is a number (a time), else NaN.
double FolderTime(const fs::path& p) {
  const std::string name = p.filename().string();
  char* end = nullptr;
  const double t = std::strtod(name.c_str(), &end);
  return (end != name.c_str() && *end == '\0') ? t : std::nan("");
}

// The data files of one function object, by start time: postProcessing/<object>/<start>/<file>.
std::vector<std::pair<double, fs::path>> ObjectFiles(const std::string& case_dir, const std::string& object,
                                                     const std::string& file) {
  std::vector<std::pair<double, fs::path>> files;
  const fs::path dir = fs::path(case_dir) / "postProcessing" / object;
  if (!fs::is_directory(dir)) return files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const double t = FolderTime(entry.path());
    if (std::isfinite(t) && fs::exists(entry.path() / file)) files.push_back({t, entry.path() / file});
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Rows of numbers of a function-object file, brackets removed; each file's rows kept up to the
// next file's start time.
std::vector<std::vector<double>> MergedRows(const std::string& case_dir, const std::string& object,
                                            const std::string& file) {
  const auto files = ObjectFiles(case_dir, object, file);
  if (files.empty()) {
    throw InputError("the CFD run in '" + case_dir + "' wrote no postProcessing/" + object + "/*/" + file);
  }
  std::vector<std::vector<double>> rows;
  for (std::size_t f = 0; f < files.size(); ++f) {
    const double next_start = f + 1 < files.size() ? files[f + 1].first : INFINITY;
    std::ifstream in(files[f].second);
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::replace(line.begin(), line.end(), '(', ' ');
      std::replace(line.begin(), line.end(), ')', ' ');
      std::stringstream values(line);
      std::vector<double> row;
      double v = 0.0;
      while (values >> v) row.push_back(v);
      if (row.empty() || row[0] > next_start + 1e-9) continue;
      if (!rows.empty() && row[0] <= rows.back()[0]) continue;
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

}  // namespace

std::vector<Eigen::Vector3d> ReadCellCentres(const std::string& field_path) {
  const std::string text = ReadTextFile(field_path, "cell centre field");
  const auto start = text.find("internalField");
  if (start == std::string::npos) throw InputError(field_path + " has no internalField");
  std::stringstream in(text.substr(start));
  std::string word;
  in >> word >> word >> word;  // internalField nonuniform List<vector>
  std::size_t count = 0;
  in >> count;
  std::string body;
  std::getline(in, body, '(');
  std::vector<Eigen::Vector3d> centres;
  centres.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    char open = 0, close = 0;
    Eigen::Vector3d c;
    if (!(in >> open >> c.x() >> c.y() >> c.z() >> close) || open != '(' || close != ')') {
      throw InputError(field_path + ": cell centre " + std::to_string(i) + " of " +
                       std::to_string(count) + " is malformed");
    }
    centres.push_back(c);
  }
  if (centres.empty()) throw InputError(field_path + " lists no cells");
  return centres;
}

std::vector<WallLoadSample> ReadWallLoads(const std::string& case_dir) {
  const auto forces = MergedRows(case_dir, "wallLoads", "force.dat");
  const auto moments = MergedRows(case_dir, "wallLoads", "moment.dat");
  std::map<double, Eigen::Vector3d> moment_at;
  for (const auto& row : moments) {
    if (row.size() >= 4) moment_at[row[0]] = Eigen::Vector3d(row[1], row[2], row[3]);
  }
  std::vector<WallLoadSample> out;
  for (const auto& row : forces) {
    const auto m = moment_at.find(row[0]);
    if (row.size() < 4 || m == moment_at.end()) continue;
    out.push_back({row[0], Eigen::Vector3d(row[1], row[2], row[3]), m->second});
  }
  return out;
}

std::vector<TimeValue> ReadLiquidVolume(const std::string& case_dir) {
  std::vector<TimeValue> out;
  for (const auto& row : MergedRows(case_dir, "liquid", "volFieldValue.dat")) {
    if (row.size() >= 2) out.push_back({row[0], row[1]});
  }
  return out;
}

SliceSamples ReadSliceSamples(const std::string& case_dir) {
  SliceSamples out;
  for (auto& row : MergedRows(case_dir, "slice", "alpha.water")) {
    out.times.push_back(row[0]);
    row.erase(row.begin());
    out.alpha.push_back(std::move(row));
  }
  return out;
}

std::string WrittenTimeFolder(const std::string& case_dir, double time) {
  for (const auto& entry : fs::directory_iterator(case_dir)) {
    const double t = FolderTime(entry.path());
    if (std::isfinite(t) && std::fabs(t - time) < 1e-9 * std::max(1.0, time)) return entry.path().string();
  }
  return {};
}

}  // namespace sloshdock::cfd
