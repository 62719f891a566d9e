#include "sloshdock/cfd/replay_history.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "sloshdock/common/config_node.h"
#include "sloshdock/common/content_hash.h"
#include "sloshdock/common/error.h"
#include "sloshdock/common/file_io.h"
#include "sloshdock/dynamics/tanker/tanker_config.h"

namespace sloshdock::cfd {

namespace fs = std::filesystem;

namespace {

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  return cells;
}

}  // namespace

ReplayHistory ReadReplayHistory(const std::string& run_dir) {
  if (!fs::is_directory(run_dir)) {
    throw InputError("option '--run' = '" + run_dir + "' is not a folder: give the --out folder "
                     "of `sloshdock simulate` or `sloshdock dock` (one episode)");
  }
  const std::string history_path = run_dir + "/history.csv";
  const std::string config_path = run_dir + "/resolved_config.yaml";
  if (!fs::exists(history_path)) {
    throw InputError("run folder '" + run_dir + "' holds no history.csv: record one with "
                     "`sloshdock dock --seed S --fill F --out DIR` (one episode) or `sloshdock "
                     "simulate`");
  }
  if (!fs::exists(config_path)) {
    throw InputError("run folder '" + run_dir + "' holds no resolved_config.yaml (the vehicle "
                     "and tank of the run)");
  }
  return ParseReplayHistory(run_dir, ReadTextFile(history_path, "history"),
                            ReadTextFile(config_path, "run config"));
}

ReplayHistory ParseReplayHistory(const std::string& run_dir, const std::string& text,
                                 const std::string& config_text) {
  ReplayHistory history;
  history.run_dir = run_dir;
  const std::string history_path = run_dir + "/history.csv";
  const std::string config_path = run_dir + "/resolved_config.yaml";
  history.history_sha = ContentHash(text);
  history.config_sha = ContentHash(config_text);

  // The vehicle and tank: the tanker sections of the resolved config (other sections ignored).
  const ConfigNode root = ConfigNode::Parse(config_text, config_path);
  dynamics::ReadTankerSpec(root, &history.tanker);
  const dynamics::TankerModel model = dynamics::BuildTankerModel(history.tanker);
  if (model.slosh.liquid_mass <= 0.0) {
    throw InputError(config_path + ": tank.fill = " + FormatNumber(history.tanker.slosh.fill) +
                     " holds no liquid: nothing to replay");
  }

  // Columns by name.
  std::stringstream in(text);
  std::string line;
  if (!std::getline(in, line)) throw InputError(history_path + " is empty");
  const std::vector<std::string> header = SplitCsvLine(line);
  std::map<std::string, int> column;
  for (int i = 0; i < static_cast<int>(header.size()); ++i) column[header[i]] = i;
  auto index = [&](const std::string& name) {
    const auto it = column.find(name);
    if (it == column.end()) {
      throw InputError(history_path + " has no column '" + name + "'" +
                       (name.rfind("pendulum_u", 0) == 0
                            ? " (the pendulum direction; re-record the episode with this version)"
                            : ""));
    }
    return it->second;
  };
  const char* const kVectors[][3] = {{"x_rsw", "y_rsw", "z_rsw"},    {"vx_rsw", "vy_rsw", "vz_rsw"},
                                     {"wx_body", "wy_body", "wz_body"}, {"pendulum_ux", "pendulum_uy", "pendulum_uz"},
                                     {"fs_x", "fs_y", "fs_z"},          {"taus_x", "taus_y", "taus_z"}};
  int vector_columns[6][3];
  for (int v = 0; v < 6; ++v) {
    for (int k = 0; k < 3; ++k) vector_columns[v][k] = index(kVectors[v][k]);
  }
  const int time_column = index("time");
  const int q_columns[4] = {index("qx"), index("qy"), index("qz"), index("q4")};

  // Rows: finite numbers only.
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;
    const std::vector<std::string> cells = SplitCsvLine(line);
    auto value = [&](int c) {
      if (c >= static_cast<int>(cells.size())) {
        throw InputError(history_path + " line " + std::to_string(line_number) + ": only " +
                         std::to_string(cells.size()) + " of " + std::to_string(header.size()) +
                         " columns");
      }
      double x = 0.0;
      try {
        x = std::stod(cells[c]);
      } catch (const std::exception&) {
        x = std::nan("");
      }
      if (!std::isfinite(x)) {
        throw InputError(history_path + " line " + std::to_string(line_number) + ", column '" +
                         header[c] + "': '" + cells[c] + "' is not a finite number");
      }
      return x;
    };
    ReplayRow row;
    row.time = value(time_column);
    Eigen::Vector3d* targets[6] = {&row.r_rsw, &row.v_rsw, &row.w_body, &row.pendulum_direction_body,
                                   &row.slosh_force_body, &row.slosh_torque_body};
    for (int v = 0; v < 6; ++v) {
      for (int k = 0; k < 3; ++k) (*targets[v])(k) = value(vector_columns[v][k]);
    }
    // The attitude and the pendulum direction are unit vectors written with 10 digits: a norm
    // off by more than 1e-6 (a zero vector, or one too small to normalise) is not a recorded one.
    const Eigen::Quaterniond q(value(q_columns[3]), value(q_columns[0]), value(q_columns[1]),
                               value(q_columns[2]));
    auto require_unit = [&](double norm, const std::string& what) {
      if (!(std::fabs(norm - 1.0) <= 1e-6)) {
        throw InputError(history_path + " line " + std::to_string(line_number) + ": " + what + " has norm " +
                         FormatNumber(norm) + ": a unit vector is required");
      }
    };
    require_unit(q.norm(), "the attitude quaternion (qx, qy, qz, q4)");
    require_unit(row.pendulum_direction_body.norm(),
                 "the pendulum direction (pendulum_ux, pendulum_uy, pendulum_uz)");
    row.q_rsw_body = q.normalized();
    row.pendulum_direction_body.normalize();
    history.rows.push_back(row);
  }
  if (history.rows.size() < 3) {
    throw InputError(history_path + " holds " + std::to_string(history.rows.size()) +
                     " rows: at least 3 are needed");
  }
  // Evenly spaced times (one row per control step).
  history.control_step = history.rows[1].time - history.rows[0].time;
  for (std::size_t k = 1; k < history.rows.size(); ++k) {
    const double step = history.rows[k].time - history.rows[k - 1].time;
    if (!(step > 0.0) || std::fabs(step - history.control_step) > 1e-6 * history.control_step + 1e-9) {
      throw InputError(history_path + ": times are not evenly spaced at row " +
                       std::to_string(k + 1) + " (t = " + FormatNumber(history.rows[k].time) + " s)");
    }
  }
  return history;
}

}  // namespace sloshdock::cfd
