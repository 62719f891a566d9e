// `sloshdock report --in DIR [--out FILE.html]`: the figures and the self-contained HTML report
// of a `sloshdock eval` folder, made by tools/eval_report.py (matplotlib, run with Debian's
// /usr/bin/python3) from the shipped data folder (data_paths.h).
#include <CLI/CLI.hpp>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "commands.h"
#include "sloshdock/eval/data_paths.h"
#include "evaluation_report.h"
#include "sloshdock/eval/evaluation.h"
#include "sloshdock/common/error.h"

namespace sloshdock::cli {

namespace {

namespace fs = std::filesystem;

struct ReportOptions {
  std::string in_dir;
  std::string out_path;  // "" = IN/report.html
};

// Single-quoted for the shell.
std::string Quote(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

}  // namespace

std::string WriteEvaluationReport(const std::string& in_dir, const std::string& out_path) {
  if (!fs::exists(fs::path(in_dir) / "summary.json")) {
    throw InputError("option '--in' = '" + in_dir +
                     "' holds no summary.json: give the --out folder of `sloshdock eval`");
  }
  const std::string data = ShippedDataDirectory();
  const std::string script = data + "/tools/eval_report.py";
  if (!fs::exists(script)) throw InputError("the report script '" + script + "' is missing");
  const char* python = "/usr/bin/python3";
  if (!fs::exists(python)) {
    throw InputError("/usr/bin/python3 is missing: install Debian's python3-matplotlib "
                     "(scripts/setup does)");
  }
  const std::string out = out_path.empty() ? in_dir + "/report.html" : out_path;
  const std::string command = std::string(python) + " " + Quote(script) + " " + Quote(in_dir) +
                              " " + Quote(data + "/models") + " " + Quote(out) + " > /dev/null";
  const int status = std::system(command.c_str());
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw InputError("the report was not written (tools/eval_report.py failed; its message is above)");
  }
  return out;
}



void RegisterReportCommand(CLI::App* app) {
  auto options = std::make_shared<ReportOptions>();
  CLI::App* command = app->add_subcommand(
      "report", "Figures (PNG, SVG) and a self-contained HTML report of a `sloshdock eval` folder");
  command->add_option("--in", options->in_dir, "the --out folder of `sloshdock eval`")->required();
  command->add_option("--out", options->out_path, "the HTML file (default: IN/report.html)");
  command->callback([options]() {
    const std::string page = WriteEvaluationReport(options->in_dir, options->out_path);
    std::printf("wrote %s and %s/figures/\n", page.c_str(), options->in_dir.c_str());
  });
}

}  // namespace sloshdock::cli
