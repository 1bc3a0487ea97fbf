// The run configuration: a validated reader over a TOML document (DESIGN.md section 5).
//
// Every parameter is read once, through a typed accessor that checks its type and range and names
// the key, the value found and the reason when it is wrong:
//
//   gouge::Config config = gouge::Config::from_file("examples/mini.toml");
//   config.apply_override("protocol.normal_load=28e3");          // from --set
//   double dt = config.require_double("time.dt", gouge::Range::positive(), "s");
//   double nu = config.get_double("materials.grain.poisson_ratio", 0.3, gouge::Range::between(0, 0.5,
//                                 gouge::Bound::closed, gouge::Bound::open));
//   for (const std::string& name : config.table_keys("materials")) { ... config.sub("materials." + name) ...
//   } config.check_no_unknown_keys();                                // every key must have been read
//   write(run_dir / "config.toml", config.resolved_toml());        // with the defaults that were used
//
// Keys are dotted paths ("materials.grain.density") relative to the table a Config refers to; the
// components are bare TOML keys, so a key name cannot itself contain a dot. A Config is a handle:
// copies and the views returned by sub() share one document and one record of the keys that were
// read, so the defaults a sub-view records and the reads it makes count for the whole document.
// Arrays of tables ([[x]]) are values like any other; there is no accessor for them yet.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gouge/core/error.hpp"

namespace gouge {

// Whether a bound of a Range includes its end point.
enum class Bound { closed, open };

// The allowed values of a number: an interval with optional, open or closed, lower and upper bounds.
// NaN is never inside a Range.
struct Range {
  std::optional<double> lower;
  std::optional<double> upper;
  Bound lower_bound = Bound::closed;
  Bound upper_bound = Bound::closed;

  static Range any() { return {}; }
  static Range positive() { return greater_than(0.0); }  // > 0
  static Range non_negative() { return at_least(0.0); }  // >= 0
  static Range at_least(double lo) { return {lo, std::nullopt, Bound::closed, Bound::closed}; }
  static Range greater_than(double lo) { return {lo, std::nullopt, Bound::open, Bound::closed}; }
  static Range at_most(double hi) { return {std::nullopt, hi, Bound::closed, Bound::closed}; }
  static Range less_than(double hi) { return {std::nullopt, hi, Bound::closed, Bound::open}; }
  static Range between(double lo, double hi, Bound lo_bound = Bound::closed, Bound hi_bound = Bound::closed) {
    return {lo, hi, lo_bound, hi_bound};
  }

  bool contains(double value) const;
  // The condition as a user reads it, e.g. "> 0", ">= 1 s", "in [0, 0.5)", "in [1, 10] m".
  std::string describe(std::string_view unit = {}) const;
};

class Config {
 public:
  // Parses a TOML file; a syntax error is a gouge::Error naming the file, line and column.
  static Config from_file(const std::string& path);
  // Parses TOML text; `source_name` stands for the file name in messages.
  static Config from_string(std::string_view text, std::string source_name = "<string>");

  // Applies one command-line assignment "a.b.c=value" (--set). The value is parsed as a TOML value
  // (1e-7, 28e3, true, "text", [1, 2], {x = 1}); a bare word that is not valid TOML (paper) is taken
  // as a string. Intermediate tables are created; an existing value is replaced. A malformed
  // assignment (no '=', an empty or invalid key, an empty value, a malformed array or quoted
  // string, a path through a value that is not a table) is a gouge::Error naming it.
  void apply_override(const std::string& assignment);

  // True if the key is in the document (defaults recorded by earlier reads count).
  bool has(std::string_view key) const;

  // Typed accessors. get_* returns `fallback` when the key is absent and records it into the
  // document (so resolved_toml() shows it); require_* fails when the key is absent. A wrong type
  // or a value outside `range` is a gouge::Error naming the key, the value and what was expected;
  // `unit` (SI, e.g. "s", "Pa") is printed with the value and the range. An integer is accepted
  // where a double is expected; a float is not accepted where an integer is expected.
  double get_double(std::string_view key, double fallback, const Range& range = Range::any(),
                    std::string_view unit = {});
  double require_double(std::string_view key, const Range& range = Range::any(), std::string_view unit = {});
  std::int64_t get_int(std::string_view key, std::int64_t fallback, const Range& range = Range::any(),
                       std::string_view unit = {});
  std::int64_t require_int(std::string_view key, const Range& range = Range::any(),
                           std::string_view unit = {});
  bool get_bool(std::string_view key, bool fallback);
  bool require_bool(std::string_view key);
  // `choices` empty: any string. Otherwise the value must be one of them (the message lists them
  // and suggests the closest one).
  std::string get_string(std::string_view key, std::string_view fallback,
                         const std::vector<std::string>& choices = {});
  std::string require_string(std::string_view key, const std::vector<std::string>& choices = {});
  // Arrays of numbers; every element must be in `range`; `length`, if given, is the required size.
  std::vector<double> get_double_array(std::string_view key, const std::vector<double>& fallback,
                                       const Range& range = Range::any(), std::string_view unit = {},
                                       std::optional<std::size_t> length = std::nullopt);
  std::vector<double> require_double_array(std::string_view key, const Range& range = Range::any(),
                                           std::string_view unit = {},
                                           std::optional<std::size_t> length = std::nullopt);

  // A view of the table at `key`; keys passed to it are relative to it. The table may be absent
  // (every get_* then returns its default, recording it). Fails if `key` holds a non-table value.
  Config sub(std::string_view key) const;
  // The names in the table at `key` ("" for this view's own table), sorted; empty if absent. Fails
  // if `key` holds a value that is not a table. Listing does not count as reading the entries.
  std::vector<std::string> table_keys(std::string_view key = {}) const;

  // Throws a gouge::Error "<where>: <key> = <value>: <reason>" for checks that involve several
  // keys (e.g. a time step above the stable limit); <where> is the file and line of the value.
  [[noreturn]] void fail_at(std::string_view key, const std::string& reason) const;
  template <typename... Args>
  [[noreturn]] void fail_at(std::string_view key, fmt::format_string<Args...> format, Args&&... args) const {
    fail_at(key, fmt::format(format, std::forward<Args>(args)...));
  }

  // After all reads: fails, listing every key under this view that was never read (each with
  // where it is and, when one is close, "did you mean ...?" among the keys asked for at its level).
  void check_no_unknown_keys() const;

  // The whole document (not only this view) as TOML text, with the defaults that were used, so
  // that running from it reproduces the run. Tables are written with their keys sorted.
  std::string resolved_toml() const;

  // The name of the source ("examples/mini.toml") and the dotted path of this view ("" for the root).
  const std::string& source_name() const;
  const std::string& prefix() const { return prefix_; }

 private:
  struct State;
  Config(std::shared_ptr<State> state, std::string prefix);
  std::string full_key(std::string_view key) const;

  std::shared_ptr<State> state_;
  std::string prefix_;
};

}  // namespace gouge
