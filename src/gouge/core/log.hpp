// Logging: a thin layer over spdlog so that every part of gouge logs the same way. A run adds a
// file sink (log.txt in the run directory); tests and benchmarks log to stderr only.
#pragma once

#include <spdlog/spdlog.h>

#include <memory>
#include <string>

namespace gouge {

// The process-wide logger "gouge" (created on first use, stderr, pattern "[level] message").
std::shared_ptr<spdlog::logger> logger();
// Adds a file sink writing to `path` (truncated, or appended to when `append`). Returns false if
// the file cannot be opened.
bool log_to_file(const std::string& path, bool append = false);
// Removes every file sink (used when a run ends).
void close_log_files();
// Sets the level from a name: trace, debug, info, warn, error, off.
void set_log_level(const std::string& level);

// A duration for a log line: "42 s", "3 min 05 s", "2 h 07 min", "1.5 d" (rounded to the last
// unit shown, so never "60 s" or "60 min"); "?" if not finite.
std::string format_duration(double seconds);

}  // namespace gouge
