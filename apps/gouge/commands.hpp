// The subcommands of the gouge program.
#pragma once

#include <string>
#include <vector>

namespace gouge {

struct RunOptions {
  std::string config_path;
  std::string output_dir;
  std::vector<std::string> overrides;  // --set key=value
  int threads = 0;                     // 0: OpenMP default
  bool overwrite = false;              // replace an existing run directory
  std::string resume_dir;              // continue the run in this directory from its checkpoint
  double progress_every = 10.0;        // wall seconds between progress lines in a log (not a terminal)
};

int command_info(const RunOptions& options);
int command_run(const RunOptions& options);

}  // namespace gouge
