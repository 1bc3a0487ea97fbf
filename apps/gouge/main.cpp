// The gouge command-line program (DESIGN.md section 1): `gouge info CONFIG` prints the model
// summary, `gouge run CONFIG -o DIR` runs it, `gouge analyze` analyses runs, `gouge sweep` runs a
// parameter sweep. Errors (gouge::Error) become a message on stderr and exit status 1.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <filesystem>

#include "analyze.hpp"
#include "commands.hpp"
#include "gouge/core/error.hpp"
#include "gouge/core/log.hpp"
#include "gouge/core/version.hpp"
#include "sweep.hpp"

int main(int argc, char** argv) {
  CLI::App app{"gouge: 2D combined finite-discrete element simulator of sheared granular fault gouge"};
  app.set_version_flag("--version", std::string("gouge ") + gouge::version_string);
  app.require_subcommand(1);
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error or off")->capture_default_str();

  gouge::RunOptions info_opts;
  auto* info = app.add_subcommand("info", "Summarise a model: bodies, nodes, elements, stable time step");
  info->add_option("config", info_opts.config_path, "configuration file (TOML)")
      ->required()
      ->check(CLI::ExistingFile);
  info->add_option("--set", info_opts.overrides, "override a configuration key: --set section.key=value");

  gouge::RunOptions run_opts;
  auto* run = app.add_subcommand("run", "Run a simulation and write its results to a run directory");
  auto* run_config =
      run->add_option("config", run_opts.config_path, "configuration file (TOML)")->check(CLI::ExistingFile);
  auto* run_output =
      run->add_option("-o,--output", run_opts.output_dir, "run directory to create (results go there)");
  auto* run_resume = run->add_option("--resume", run_opts.resume_dir,
                                     "continue the run in this directory from its checkpoint.h5")
                         ->check(CLI::ExistingDirectory);
  run_resume->excludes(run_config)->excludes(run_output);
  auto* run_fork =
      run->add_option("--fork", run_opts.fork_dir,
                      "start a new run (-o DIR) from this run directory's checkpoint.h5, with "
                      "--set for the numerics and output only (time.dt, output.record_every, ...)")
          ->check(CLI::ExistingDirectory);
  run_fork->excludes(run_config)->excludes(run_resume);
  run->add_option("--set", run_opts.overrides, "override a configuration key: --set section.key=value");
  run->add_flag("--overwrite", run_opts.overwrite, "replace the run directory if it exists");
  info->add_option("--threads", info_opts.threads,
                   "number of OpenMP threads for the timing (default: all cores)")
      ->check(CLI::Range(1, 1024));
  run->add_option("--threads", run_opts.threads, "number of OpenMP threads (default: all cores)")
      ->check(CLI::Range(1, 1024));
  run->add_option("--progress-every", run_opts.progress_every,
                  "seconds of wall time between progress lines when the log is not a terminal (default 10)")
      ->check(CLI::Range(0.1, 86400.0));

  gouge::AnalyzeOptions analyze_opts;
  double analyze_from = 0.0, analyze_until = 0.0;
  auto* analyze = app.add_subcommand("analyze", "Analyse runs: seismic moment, slip events, statistics");
  analyze->add_option("run_dirs", analyze_opts.run_dirs, "run directories, or a directory of runs (a sweep)")
      ->required();
  auto* analyze_from_opt = analyze->add_option(
      "--from", analyze_from, "start of the analysed window, in seconds of shear (default 3)");
  auto* analyze_until_opt = analyze->add_option(
      "--until", analyze_until, "end of the analysed window, in seconds of shear (default: the last record)");
  analyze
      ->add_option("--set", analyze_opts.overrides,
                   "override an analysis parameter: --set analysis.key=value")
      ->allow_extra_args(false);
  analyze->add_option("-o,--output", analyze_opts.output_dir,
                      "where the sweep table goes (default: common parent)");

  gouge::SweepOptions sweep_opts;
  auto* sweep =
      app.add_subcommand("sweep", "Run a parameter sweep: one run directory per combination of values");
  sweep->add_option("config", sweep_opts.config_path,
                    "configuration file (TOML); with --resume, optional (or the sweep directory)");
  sweep
      ->add_option("--set", sweep_opts.overrides,
                   "override a key for every case (section.key=value) or sweep it (section.key=v1,v2,...)")
      ->allow_extra_args(false);
  sweep->add_option("-o,--output", sweep_opts.output_dir, "sweep directory (one run directory per case)");
  sweep->add_option("--jobs", sweep_opts.jobs, "cases at once (default: cores / threads-per-job)")
      ->check(CLI::Range(1, 1024));
  sweep
      ->add_option("--threads-per-job", sweep_opts.threads_per_job,
                   "OpenMP threads of each case (default 1, or as the sweep directory records)")
      ->check(CLI::Range(1, 1024));
  sweep->add_flag("--slurm", sweep_opts.slurm,
                  "write DIR/sweep.slurm (a Slurm job array) instead of running");
  sweep->add_flag("--resume", sweep_opts.resume, "continue the sweep recorded in DIR/sweep.json");
  sweep->add_flag("--fixed-threads", sweep_opts.fixed_threads,
                  "keep --threads-per-job to the end (by default, once no case is left to start, the "
                  "last running cases are resumed with the idle cores' threads)");
  sweep
      ->add_option(
          "--progress-every", sweep_opts.progress_every,
          "seconds of wall time between the progress lines in each case's log (default 10, or as the "
          "sweep directory records)")
      ->check(CLI::Range(0.1, 86400.0));

  CLI11_PARSE(app, argc, argv);
  try {
    gouge::set_log_level(log_level);
    if (*info) return gouge::command_info(info_opts);
    if (*run) {
      const bool from_config = !run_opts.config_path.empty(), forking = !run_opts.fork_dir.empty();
      const bool has_output = !run_opts.output_dir.empty();
      if ((from_config || forking) != has_output ||
          (run_opts.resume_dir.empty() && !from_config && !forking)) {
        std::fprintf(stderr, "gouge run: give CONFIG -o DIR, --resume DIR, or --fork SOURCE_DIR -o DIR\n");
        return 1;
      }
      return gouge::command_run(run_opts);
    }
    if (*sweep) {
      sweep_opts.command_line.assign(argv, argv + argc);
      // `gouge sweep --resume DIR`: the sweep directory in the place of CONFIG.
      if (sweep_opts.resume && sweep_opts.output_dir.empty() && !sweep_opts.config_path.empty() &&
          std::filesystem::is_directory(sweep_opts.config_path)) {
        sweep_opts.output_dir = sweep_opts.config_path;
        sweep_opts.config_path.clear();
      }
      return gouge::command_sweep(sweep_opts);
    }
    if (*analyze) {
      if (*analyze_from_opt) analyze_opts.from = analyze_from;
      if (*analyze_until_opt) analyze_opts.until = analyze_until;
      return gouge::command_analyze(analyze_opts);
    }
  } catch (const gouge::Error& e) {
    std::fprintf(stderr, "gouge: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gouge: internal error: %s\n", e.what());
    return 2;
  }
  return 0;
}
