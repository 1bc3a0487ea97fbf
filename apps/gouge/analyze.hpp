// `gouge analyze RUN_DIR... [--from SECONDS] [--until SECONDS] [--set analysis.KEY=VALUE] [-o DIR]`: the
// analysis of runs (src/gouge/analysis/, docs/analysis.md). Each run directory gets analysis.h5 and
// summary.json; several runs (or a directory of runs) also get a table against normal load,
// sweep_summary.json and sweep_summary.csv.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace gouge {

struct AnalyzeOptions {
  std::vector<std::string> run_dirs;   // run directories, or directories holding run directories
  std::optional<double> from;          // s of shear (replaces analysis.from)
  std::optional<double> until;         // s of shear (replaces analysis.until)
  std::vector<std::string> overrides;  // --set analysis.key=value
  std::string output_dir;              // where the sweep table goes (default: the common parent)
};

int command_analyze(const AnalyzeOptions& options);

}  // namespace gouge
