#include "gouge/core/log.hpp"

#include <fmt/format.h>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>

#include <algorithm>
#include <cmath>

#include "gouge/core/error.hpp"

namespace gouge {

std::shared_ptr<spdlog::logger> logger() {
  static std::shared_ptr<spdlog::logger> instance = [] {
    auto sink = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
    auto l = std::make_shared<spdlog::logger>("gouge", sink);
    l->set_pattern("[%l] %v");
    l->set_level(spdlog::level::info);
    l->flush_on(spdlog::level::info);
    return l;
  }();
  return instance;
}

bool log_to_file(const std::string& path, bool append) {
  try {
    auto sink = std::make_shared<spdlog::sinks::basic_file_sink_mt>(path, !append);
    sink->set_pattern("%Y-%m-%d %H:%M:%S.%e [%l] %v");
    logger()->sinks().push_back(sink);
    return true;
  } catch (const spdlog::spdlog_ex&) {
    return false;
  }
}

void close_log_files() {
  auto& sinks = logger()->sinks();
  logger()->flush();
  sinks.erase(std::remove_if(sinks.begin(), sinks.end(),
                             [](const spdlog::sink_ptr& s) {
                               return dynamic_cast<spdlog::sinks::basic_file_sink_mt*>(s.get()) != nullptr;
                             }),
              sinks.end());
}

void set_log_level(const std::string& level) {
  const auto l = spdlog::level::from_str(level);
  if (l == spdlog::level::off && level != "off") {
    fail("log level '{}' is not one of trace, debug, info, warn, error, off", level);
  }
  logger()->set_level(l);
}

std::string format_duration(double s) {
  if (!std::isfinite(s)) return "?";
  const double whole = std::round(std::max(s, 0.0));  // s
  if (whole < 60.0) return fmt::format("{:.0f} s", whole);
  if (whole < 3600.0)
    return fmt::format("{:.0f} min {:02.0f} s", std::floor(whole / 60.0), std::fmod(whole, 60.0));
  const double minutes = std::round(whole / 60.0);
  if (minutes < 24.0 * 60.0)
    return fmt::format("{:.0f} h {:02.0f} min", std::floor(minutes / 60.0), std::fmod(minutes, 60.0));
  return fmt::format("{:.1f} d", s / 86400.0);
}

}  // namespace gouge
