// `hvio demo`: the whole loop for a new user. Simulates a take-off, runs the paper system and
// the VINS-Fusion-like baseline on it, evaluates both and prints the comparison table.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "apps/commands.h"
#include "apps/embedded_configs.h"
#include "eval/compare.h"
#include "io/atomic_file.h"
#include "io/staged_directory.h"

namespace hvio::app {
namespace {
namespace fs = std::filesystem;

struct DemoOptions {
  std::string out;
  double duration_s = 0.0;
  bool plots = true;
  std::vector<std::string> command_line;  // for report.html
};

std::string makeOutDir(const std::string& requested) {
  if (!requested.empty()) {
    StagedDirectory::prepareInPlace(requested, "demo", "--out");
    return requested;
  }
  std::string pattern = (fs::temp_directory_path() / "hvio-demo-XXXXXX").string();
  if (!mkdtemp(pattern.data())) throw std::runtime_error("cannot create a temporary folder");
  return pattern;
}

void writeEmbeddedConfigs(const fs::path& dir) {
  for (const auto& [name, text] : kEmbeddedConfigs) {
    const fs::path path = dir / name;
    fs::create_directories(path.parent_path());
    writeFileAtomically(path.string(), [text = text](std::ostream& out) { out << text; });
  }
}

void runDemo(const DemoOptions& options) {
  const fs::path out = makeOutDir(options.out);
  const fs::path configs = out / "configs";
  writeEmbeddedConfigs(configs);
  const std::string dataset = (out / "vertical_takeoff").string();
  std::vector<std::string> sim_overrides;
  if (options.duration_s > 0.0) {
    sim_overrides.push_back("duration_s=" + std::to_string(options.duration_s));
  }
  simulateScenario((configs / "sim/vertical_takeoff.yaml").string(), sim_overrides, dataset);

  eval::CompareOptions compare;
  compare.datasets = {dataset};
  // Baseline first: the table's change column then reads as the paper's gain over it.
  compare.configs = {(configs / "baseline.yaml").string(), (configs / "paper.yaml").string()};
  compare.out_dir = (out / "compare").string();
  compare.eval.plots = options.plots;
  compare.command_line = options.command_line;
  const eval::CompareResult result = eval::runComparison(compare);
  std::ifstream table(result.compare_md);
  std::cout << table.rdbuf() << "\nEverything is in " << out.string() << ":\n"
            << "  dataset   " << dataset << "\n  configs   " << configs.string() << "\n  table     "
            << result.compare_md << "\n  report    " << result.report_html << "\n";
  for (const auto& row : result.rows) {
    if (!row.eval_dir.empty()) std::cout << "  eval      " << row.eval_dir << "\n";
  }
  for (const std::string& file : result.plots.files) std::cout << "  plot      " << file << "\n";
  if (result.failed > 0) {
    throw std::runtime_error(std::to_string(result.failed) + " demo run(s) failed");
  }
}

}  // namespace

void addDemoCommand(CLI::App& app, const std::vector<std::string>& argv) {
  auto options = std::make_shared<DemoOptions>();
  options->command_line = argv;
  CLI::App* cmd = app.add_subcommand(
      "demo",
      "simulate a take-off, run the paper system and the VINS-Fusion-like baseline, evaluate "
      "both and print the comparison");
  cmd->add_option("--out", options->out, "output folder (default: a new temporary folder)");
  cmd->add_option("--duration", options->duration_s,
                  "seconds to simulate (default: the whole take-off scenario)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag(
      "--no-plots", [options](int64_t) { options->plots = false; }, "skip the plots");
  cmd->callback([options] { runDemo(*options); });
}

}  // namespace hvio::app
