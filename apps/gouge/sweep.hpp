// `gouge sweep CONFIG --set a.b=v1,v2,... [--set c.d=w] -o DIR [--jobs N] [--threads-per-job T]
// [--slurm] [--resume]` (docs/sweep.md): one `gouge run` per combination of the listed values, each
// in its own run directory DIR/<case>, run as separate processes at most N at a time; a sweep that
// was interrupted resumes where it stopped; `--slurm` writes a job-array script instead. When no
// case is left to start, the cores of the finished ones go to those still running (each is
// interrupted and resumed with more threads), unless `--fixed-threads`.
#pragma once

#include <string>
#include <vector>

namespace gouge {

struct SweepOptions {
  std::string config_path;                // the configuration every case starts from
  std::vector<std::string> overrides;     // --set key=value; a comma list of values is an axis
  std::string output_dir;                 // the sweep directory
  int jobs = 0;                           // cases at once; 0: cores / threads_per_job, at least 1
  int threads_per_job = 0;                // OpenMP threads of each case; 0: as recorded, or 1
  bool slurm = false;                     // write DIR/sweep.slurm instead of running
  bool resume = false;                    // continue the sweep recorded in DIR/sweep.json
  bool fixed_threads = false;             // never give idle cores to the last running cases
  double progress_every = 0.0;            // wall seconds between the cases' progress lines; 0: as
                                          // recorded in the sweep directory, or 10
  std::vector<std::string> command_line;  // as typed, for the manifest
};

int command_sweep(const SweepOptions& options);

}  // namespace gouge
