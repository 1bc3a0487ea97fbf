// Validated reader over a TOML document (see config.hpp). toml++ is used only in this file.
#include "gouge/io/config.hpp"

#include <fmt/format.h>

#include <toml++/toml.h>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <utility>

namespace gouge {

// ---------------------------------------------------------------------------------------------
// Range

bool Range::contains(double value) const {
  if (std::isnan(value)) return false;
  if (lower && (lower_bound == Bound::open ? !(value > *lower) : !(value >= *lower))) return false;
  if (upper && (upper_bound == Bound::open ? !(value < *upper) : !(value <= *upper))) return false;
  return true;
}

std::string Range::describe(std::string_view unit) const {
  const std::string u = unit.empty() ? std::string() : fmt::format(" {}", unit);
  if (lower && upper) {
    return fmt::format("in {}{}, {}{}{}", lower_bound == Bound::open ? '(' : '[', *lower, *upper,
                       upper_bound == Bound::open ? ')' : ']', u);
  }
  if (lower) return fmt::format("{} {}{}", lower_bound == Bound::open ? ">" : ">=", *lower, u);
  if (upper) return fmt::format("{} {}{}", upper_bound == Bound::open ? "<" : "<=", *upper, u);
  return "a number";
}

// ---------------------------------------------------------------------------------------------
// Helpers

namespace {

std::vector<std::string> split_key(std::string_view key) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    parts.emplace_back(
        key.substr(start, dot == std::string_view::npos ? std::string_view::npos : dot - start));
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }
  return parts;
}

bool is_bare_key(std::string_view part) {
  if (part.empty()) return false;
  return std::all_of(part.begin(), part.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-';
  });
}

// Empty string if `key` is a valid dotted path of bare keys, else the reason it is not.
std::string key_problem(std::string_view key) {
  if (key.empty()) return "the key is empty";
  for (const std::string& part : split_key(key)) {
    if (part.empty()) return fmt::format("the key '{}' has an empty component", key);
    if (!is_bare_key(part)) {
      return fmt::format("the key component '{}' has a character other than A-Z a-z 0-9 _ -", part);
    }
  }
  return {};
}

std::string_view trim(std::string_view s) {
  const auto is_space = [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; };
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

std::string parent_of(const std::string& key) {
  const std::size_t dot = key.rfind('.');
  return dot == std::string::npos ? std::string() : key.substr(0, dot);
}

std::string join(const std::string& prefix, std::string_view key) {
  if (prefix.empty()) return std::string(key);
  if (key.empty()) return prefix;
  return fmt::format("{}.{}", prefix, key);
}

const char* type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a floating-point number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    case toml::node_type::none:
      break;
  }
  return "nothing";
}

std::string quoted(std::string_view s) {
  return fmt::format("\"{}\"", s);
}

// A key as TOML writes it: bare if it can be, else a quoted basic string.
std::string toml_key(std::string_view key) {
  if (is_bare_key(key)) return std::string(key);
  std::ostringstream out;
  out << toml::toml_formatter{toml::value<std::string>(std::string(key)), toml::format_flags::none};
  return out.str();
}

// A value in TOML syntax, with floats in their shortest form that reads back bit for bit (toml++
// itself may print 17 significant digits: 0.29999999999999999). Tables become inline tables.
std::string toml_value(const toml::node& node) {
  if (const auto* d = node.as_floating_point()) {
    const double v = d->get();
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    std::string text = fmt::format("{}", v);
    if (text.find_first_of(".eE") == std::string::npos) text += ".0";
    return text;
  }
  if (const auto* array = node.as_array()) {
    std::string text = "[";
    for (std::size_t i = 0; i < array->size(); ++i) {
      text += (i == 0 ? "" : ", ") + toml_value(*array->get(i));
    }
    return text + "]";
  }
  if (const auto* table = node.as_table()) {
    std::string text = "{";
    bool first = true;
    for (const auto& [name, child] : *table) {
      text += fmt::format("{} {} = {}", first ? "" : ",", toml_key(name.str()), toml_value(child));
      first = false;
    }
    return text + (first ? "}" : " }");
  }
  std::ostringstream out;
  node.visit([&out](const auto& n) { out << toml::toml_formatter{n, toml::format_flags::none}; });
  return out.str();
}

// An array that TOML writes as [[name]] sections.
bool is_array_of_tables(const toml::node& node) {
  const auto* array = node.as_array();
  return array != nullptr && !array->empty() &&
         std::all_of(array->begin(), array->end(), [](const toml::node& n) { return n.is_table(); });
}

// Writes the table at `path` (values first, then sub-tables as [path.name] sections).
void write_table(std::string& out, const std::string& path, const toml::table& table, bool array_element) {
  bool has_values = false;
  for (const auto& [name, child] : table) {
    if (!child.is_table() && !is_array_of_tables(child)) has_values = true;
  }
  if (!path.empty() && (has_values || table.empty() || array_element)) {
    out += array_element ? fmt::format("\n[[{}]]\n", path) : fmt::format("\n[{}]\n", path);
  }
  for (const auto& [name, child] : table) {
    if (!child.is_table() && !is_array_of_tables(child)) {
      out += fmt::format("{} = {}\n", toml_key(name.str()), toml_value(child));
    }
  }
  for (const auto& [name, child] : table) {
    const std::string child_path = path.empty() ? toml_key(name.str()) : path + "." + toml_key(name.str());
    if (const auto* sub = child.as_table()) {
      write_table(out, child_path, *sub, false);
    } else if (is_array_of_tables(child)) {
      for (const toml::node& element : *child.as_array())
        write_table(out, child_path, *element.as_table(), true);
    }
  }
}

// The value as a user reads it in a message, shortened if long.
std::string value_text(const toml::node& node) {
  std::string text = node.is_table() ? std::string("(a table)") : toml_value(node);
  constexpr std::size_t max_length = 80;
  if (text.size() > max_length) text = text.substr(0, max_length - 3) + "...";
  return text;
}

// Levenshtein distance, case-insensitive.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// The candidate closest to `word`, if it is close enough to be a likely misspelling.
std::optional<std::string> closest(std::string_view word, const std::set<std::string>& candidates) {
  const std::size_t limit = word.size() <= 4 ? 1 : word.size() <= 10 ? 2 : 3;
  std::optional<std::string> best;
  std::size_t best_distance = limit + 1;
  for (const std::string& candidate : candidates) {
    const std::size_t d = edit_distance(word, candidate);
    if (d < best_distance) {
      best_distance = d;
      best = candidate;
    }
  }
  return best;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// State

struct Config::State {
  toml::table doc;
  std::string source;
  std::set<std::string> read;                     // full keys whose values were read
  std::set<std::string> asked;                    // full keys asked for in any way (for suggestions)
  std::map<std::string, std::string> overridden;  // full key -> the --set assignment that set it

  // The node at `full`, or nullptr if absent. Fails if a component on the way is not a table.
  toml::node* find(const std::string& full) {
    if (full.empty()) return &doc;
    toml::node* node = &doc;
    std::string path;
    for (const std::string& part : split_key(full)) {
      toml::table* table = node->as_table();
      if (table == nullptr) {
        fail("{}: {} = {}: expected a table (holding {}), found {}", where(path, node), path,
             value_text(*node), full, type_name(*node));
      }
      node = table->get(part);
      if (node == nullptr) return nullptr;
      path = join(path, part);
    }
    return node;
  }

  // Inserts `value` at `full`, creating intermediate tables; replaces an existing value.
  template <typename T>
  void insert(const std::string& full, T&& value) {
    const std::vector<std::string> parts = split_key(full);
    toml::table* table = &doc;
    std::string path;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
      path = join(path, parts[i]);
      toml::node* node = table->get(parts[i]);
      if (node == nullptr) {
        table = table->insert(parts[i], toml::table{}).first->second.as_table();
      } else if (node->is_table()) {
        table = node->as_table();
      } else {
        fail("{}: {} = {}: expected a table (holding {}), found {}", where(path, node), path,
             value_text(*node), full, type_name(*node));
      }
    }
    table->insert_or_assign(parts.back(), std::forward<T>(value));
  }

  // Where the value at `full` came from: "--set a.b=1", "file.toml:12", or "file.toml (default)".
  std::string where(const std::string& full, const toml::node* node) const {
    for (std::string p = full.substr(0, full.find('['));; p = parent_of(p)) {
      if (const auto it = overridden.find(p); it != overridden.end())
        return fmt::format("--set {}", it->second);
      if (p.empty()) break;
    }
    if (node != nullptr && node->source().begin.line > 0) {
      return fmt::format("{}:{}", source, node->source().begin.line);
    }
    return fmt::format("{} (default)", source);
  }

  [[noreturn]] void fail_value(const std::string& full, const toml::node& node,
                               const std::string& reason) const {
    fail("{}: {} = {}: {}", where(full, &node), full, value_text(node), reason);
  }

  [[noreturn]] void fail_type(const std::string& full, const toml::node& node,
                              std::string_view expected) const {
    fail_value(full, node, fmt::format("expected {}, found {}", expected, type_name(node)));
  }

  [[noreturn]] void fail_missing(const std::string& full, std::string_view expected) const {
    fail("{}: {} is required ({}) but not given", source, full, expected);
  }

  // The number held by `node` (integer or float) at `full`, checked against `range`.
  double number(const std::string& full, const toml::node& node, const Range& range, std::string_view unit) {
    double value = 0.0;
    if (const auto* d = node.as_floating_point()) {
      value = d->get();
    } else if (const auto* i = node.as_integer()) {
      value = static_cast<double>(i->get());
    } else {
      fail_type(full, node, "a number");
    }
    check_range(full, node, value, range, unit);
    return value;
  }

  void check_range(const std::string& full, const toml::node& node, double value, const Range& range,
                   std::string_view unit) const {
    if (std::isnan(value)) fail_value(full, node, "must be a number, not nan");
    if (!range.contains(value)) fail_value(full, node, fmt::format("must be {}", range.describe(unit)));
  }

  void check_key(const std::string& full) const {
    if (const std::string problem = key_problem(full); !problem.empty()) {
      fail("{}: invalid configuration key '{}': {}", source, full, problem);
    }
  }

  // Marks `full` as asked for and returns its node (nullptr if absent).
  toml::node* ask(const std::string& full) {
    check_key(full);
    asked.insert(full);
    return find(full);
  }

  // True if `path` is an asked key or a table holding one.
  bool known(const std::string& path) const {
    if (path.empty() || asked.count(path) != 0) return true;
    const std::string below = path + ".";
    const auto it = asked.lower_bound(below);
    return it != asked.end() && it->compare(0, below.size(), below) == 0;
  }

  // The names asked for directly inside the table at `parent`.
  std::set<std::string> known_names_in(const std::string& parent) const {
    std::set<std::string> names;
    const std::string below = parent.empty() ? std::string() : parent + ".";
    for (auto it = asked.lower_bound(below); it != asked.end() && it->compare(0, below.size(), below) == 0;
         ++it) {
      const std::string rest = it->substr(below.size());
      names.insert(rest.substr(0, rest.find('.')));
    }
    return names;
  }

  // " (did you mean x.y?)" for an unknown key, or "".
  std::string suggestion(const std::string& full) const {
    const std::vector<std::string> parts = split_key(full);
    std::string path;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      const std::string next = join(path, parts[i]);
      if (!known(next)) {
        const auto best = closest(parts[i], known_names_in(path));
        if (!best) return {};
        std::string fixed = join(path, *best);
        for (std::size_t j = i + 1; j < parts.size(); ++j) fixed = join(fixed, parts[j]);
        return fmt::format(" (did you mean {}?)", fixed);
      }
      path = next;
    }
    return {};
  }

  // Collects every key at or below `path` that was never read.
  void collect_unknown(const std::string& path, const toml::node& node, std::vector<std::string>& out) const {
    if (const auto* table = node.as_table()) {
      if (table->empty() && !path.empty() && !known(path)) {
        out.push_back(fmt::format("{}: {} (an empty table){}", where(path, &node), path, suggestion(path)));
      }
      for (const auto& [name, child] : *table) collect_unknown(join(path, toml_key(name.str())), child, out);
      return;
    }
    if (read.count(path) == 0) {
      out.push_back(
          fmt::format("{}: {} = {}{}", where(path, &node), path, value_text(node), suggestion(path)));
    }
  }
};

// ---------------------------------------------------------------------------------------------
// Config

Config::Config(std::shared_ptr<State> state, std::string prefix)
    : state_(std::move(state)), prefix_(std::move(prefix)) {}

Config Config::from_file(const std::string& path) {
  auto state = std::make_shared<State>();
  state->source = path;
  try {
    state->doc = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    const auto& begin = e.source().begin;
    if (begin.line == 0) fail("cannot read configuration file {}: {}", path, e.description());
    fail("{}:{}:{}: TOML syntax error: {}", path, begin.line, begin.column, e.description());
  }
  return Config(std::move(state), {});
}

Config Config::from_string(std::string_view text, std::string source_name) {
  auto state = std::make_shared<State>();
  state->source = std::move(source_name);
  try {
    state->doc = toml::parse(text, state->source);
  } catch (const toml::parse_error& e) {
    const auto& begin = e.source().begin;
    fail("{}:{}:{}: TOML syntax error: {}", state->source, begin.line, begin.column, e.description());
  }
  return Config(std::move(state), {});
}

const std::string& Config::source_name() const {
  return state_->source;
}

std::string Config::full_key(std::string_view key) const {
  return join(prefix_, key);
}

void Config::apply_override(const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos) fail("--set {}: expected key=value", assignment);
  const std::string key = full_key(trim(std::string_view(assignment).substr(0, eq)));
  const std::string_view value = trim(std::string_view(assignment).substr(eq + 1));
  if (const std::string problem = key_problem(key); !problem.empty())
    fail("--set {}: {}", assignment, problem);
  if (value.empty()) fail("--set {}: the value is empty (write \"\" for an empty string)", assignment);
  if (value.find('\n') != std::string_view::npos) fail("--set {}: the value spans several lines", assignment);

  toml::table parsed;
  try {
    const std::string text = fmt::format("value = {}", value);
    parsed = toml::parse(std::string_view(text), std::string_view("--set"));
  } catch (const toml::parse_error& e) {
    // A bare word (paper, fault_gouge) is a string; text that looks like an array, a table or a
    // quoted string but does not parse is a mistake.
    const char first = value.front();
    if (first == '[' || first == '{' || first == '"' || first == '\'') {
      fail("--set {}: the value {} is not valid TOML: {}", assignment, value, e.description());
    }
    parsed.insert_or_assign("value", std::string(value));
  }
  toml::node* new_value = parsed.get("value");
  if (parsed.size() != 1 || new_value == nullptr) fail("--set {}: expected a single value", assignment);

  if (const toml::node* existing = state_->find(key); existing != nullptr) {
    if (existing->is_table() && !new_value->is_table()) {
      fail("--set {}: {} is a table; set the keys inside it (e.g. {}.name=value)", assignment, key, key);
    }
  }
  new_value->visit([&](auto& v) { state_->insert(key, std::move(v)); });
  state_->overridden[key] = assignment;
}

bool Config::has(std::string_view key) const {
  return state_->ask(full_key(key)) != nullptr;
}

double Config::get_double(std::string_view key, double fallback, const Range& range, std::string_view unit) {
  const std::string full = full_key(key);
  if (const toml::node* node = state_->ask(full)) {
    state_->read.insert(full);
    return state_->number(full, *node, range, unit);
  }
  state_->insert(full, fallback);
  state_->read.insert(full);
  return fallback;
}

double Config::require_double(std::string_view key, const Range& range, std::string_view unit) {
  const std::string full = full_key(key);
  const toml::node* node = state_->ask(full);
  if (node == nullptr) {
    state_->fail_missing(full, unit.empty() ? std::string("a number") : fmt::format("a number in {}", unit));
  }
  state_->read.insert(full);
  return state_->number(full, *node, range, unit);
}

std::int64_t Config::get_int(std::string_view key, std::int64_t fallback, const Range& range,
                             std::string_view unit) {
  const std::string full = full_key(key);
  if (const toml::node* node = state_->ask(full)) {
    state_->read.insert(full);
    const auto* value = node->as_integer();
    if (value == nullptr) state_->fail_type(full, *node, "an integer");
    state_->check_range(full, *node, static_cast<double>(value->get()), range, unit);
    return value->get();
  }
  state_->insert(full, fallback);
  state_->read.insert(full);
  return fallback;
}

std::int64_t Config::require_int(std::string_view key, const Range& range, std::string_view unit) {
  const std::string full = full_key(key);
  const toml::node* node = state_->ask(full);
  if (node == nullptr) state_->fail_missing(full, "an integer");
  state_->read.insert(full);
  const auto* value = node->as_integer();
  if (value == nullptr) state_->fail_type(full, *node, "an integer");
  state_->check_range(full, *node, static_cast<double>(value->get()), range, unit);
  return value->get();
}

bool Config::get_bool(std::string_view key, bool fallback) {
  const std::string full = full_key(key);
  if (state_->ask(full) == nullptr) {
    state_->insert(full, fallback);
    state_->read.insert(full);
    return fallback;
  }
  return require_bool(key);
}

bool Config::require_bool(std::string_view key) {
  const std::string full = full_key(key);
  const toml::node* node = state_->ask(full);
  if (node == nullptr) state_->fail_missing(full, "true or false");
  state_->read.insert(full);
  const auto* value = node->as_boolean();
  if (value == nullptr) state_->fail_type(full, *node, "a boolean (true or false)");
  return value->get();
}

std::string Config::get_string(std::string_view key, std::string_view fallback,
                               const std::vector<std::string>& choices) {
  const std::string full = full_key(key);
  if (state_->ask(full) == nullptr) {
    state_->insert(full, std::string(fallback));
    state_->read.insert(full);
    return std::string(fallback);
  }
  return require_string(key, choices);
}

std::string Config::require_string(std::string_view key, const std::vector<std::string>& choices) {
  const std::string full = full_key(key);
  const toml::node* node = state_->ask(full);
  std::string listed;
  for (const std::string& choice : choices) listed += (listed.empty() ? "" : ", ") + quoted(choice);
  if (node == nullptr) {
    state_->fail_missing(full, choices.empty() ? std::string("a string") : fmt::format("one of {}", listed));
  }
  state_->read.insert(full);
  const auto* value = node->as_string();
  if (value == nullptr) state_->fail_type(full, *node, "a string");
  const std::string& text = value->get();
  if (!choices.empty() && std::find(choices.begin(), choices.end(), text) == choices.end()) {
    const auto best = closest(text, std::set<std::string>(choices.begin(), choices.end()));
    state_->fail_value(full, *node,
                       fmt::format("must be one of {}{}", listed,
                                   best ? fmt::format(" (did you mean {}?)", quoted(*best)) : std::string()));
  }
  return text;
}

std::vector<double> Config::get_double_array(std::string_view key, const std::vector<double>& fallback,
                                             const Range& range, std::string_view unit,
                                             std::optional<std::size_t> length) {
  const std::string full = full_key(key);
  if (state_->ask(full) == nullptr) {
    toml::array array;
    for (double v : fallback) array.push_back(v);
    state_->insert(full, std::move(array));
    state_->read.insert(full);
    return fallback;
  }
  return require_double_array(key, range, unit, length);
}

std::vector<double> Config::require_double_array(std::string_view key, const Range& range,
                                                 std::string_view unit, std::optional<std::size_t> length) {
  const std::string full = full_key(key);
  const toml::node* node = state_->ask(full);
  if (node == nullptr) state_->fail_missing(full, "an array of numbers");
  state_->read.insert(full);
  const auto* array = node->as_array();
  if (array == nullptr) state_->fail_type(full, *node, "an array of numbers");
  if (length && array->size() != *length) {
    state_->fail_value(full, *node, fmt::format("must have {} elements, has {}", *length, array->size()));
  }
  std::vector<double> values;
  values.reserve(array->size());
  for (std::size_t i = 0; i < array->size(); ++i) {
    values.push_back(state_->number(fmt::format("{}[{}]", full, i), *array->get(i), range, unit));
  }
  return values;
}

Config Config::sub(std::string_view key) const {
  const std::string full = full_key(key);
  if (const toml::node* node = state_->ask(full); node != nullptr && !node->is_table()) {
    state_->fail_type(full, *node, "a table");
  }
  return Config(state_, full);
}

std::vector<std::string> Config::table_keys(std::string_view key) const {
  const std::string full = full_key(key);
  const toml::node* node = full.empty() ? &state_->doc : state_->ask(full);
  std::vector<std::string> names;
  if (node == nullptr) return names;
  const auto* table = node->as_table();
  if (table == nullptr) state_->fail_type(full, *node, "a table");
  for (const auto& [name, child] : *table) names.emplace_back(name.str());
  return names;
}

void Config::fail_at(std::string_view key, const std::string& reason) const {
  const std::string full = full_key(key);
  const toml::node* node = state_->find(full);
  if (node == nullptr) fail("{}: {}: {}", state_->source, full, reason);
  state_->fail_value(full, *node, reason);
}

void Config::check_no_unknown_keys() const {
  const toml::node* node = state_->find(prefix_);
  if (node == nullptr) return;
  std::vector<std::string> unknown;
  state_->collect_unknown(prefix_, *node, unknown);
  if (unknown.empty()) return;
  std::string message = fmt::format(
      "{}: {} unknown configuration key{} (not used by gouge; see docs/config.md):", state_->source,
      unknown.size(), unknown.size() == 1 ? "" : "s");
  for (const std::string& line : unknown) message += "\n  " + line;
  throw Error(message);
}

std::string Config::resolved_toml() const {
  std::string out;
  write_table(out, {}, state_->doc, false);
  if (!out.empty() && out.front() == '\n') out.erase(0, 1);
  return out;
}

}  // namespace gouge
