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
  std::string fork_dir;                // start a new run (output_dir) from this run's checkpoint
  double progress_every = 10.0;        // wall seconds between progress lines in a log (not a terminal)
};

// The configuration keys that may change when a run goes on (`gouge run --resume DIR --set key=value`,
// `gouge sweep --resume DIR --set key=value`): they change neither the model nor the steps done.
inline const std::vector<std::string> continuable_keys = {"protocol.shear_duration"};
// Whether a `key=value` assignment sets one of continuable_keys (the key with its blanks trimmed).
bool is_continuable(const std::string& assignment);
// The keys a fork may change (`gouge run --fork SRC -o DIR --set key=value`): the numerics (time
// step, multi-rate plates, the contact's penalty potential) and the output from the checkpoint on,
// and the shear's duration; never the model, its loads or the steps done.
inline const std::vector<std::string> forkable_keys = {"protocol.shear_duration", "time.dt",
                                                       "time.composite_every",    "output.record_every",
                                                       "output.snapshot_every",   "output.checkpoint_every",
                                                       "contact.potential"};

int command_info(const RunOptions& options);
int command_run(const RunOptions& options);

}  // namespace gouge
