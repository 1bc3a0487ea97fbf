// `gouge sweep`: a parameter sweep as one `gouge run` per case (docs/sweep.md).
//
// The steps, in order: (1) split the --set assignments into fixed ones and axes (a comma list of
// values), (2) form the cases (the Cartesian product of the axes, the first axis varying slowest)
// and name their directories from the swept values, (3) resolve and validate every case's
// configuration exactly as `gouge run` would (nothing starts if one is wrong), (4) check an existing
// DIR/sweep.json against these cases, (5) find each case's state from its run directory (finished:
// run_summary.json; interrupted: checkpoint.h5; otherwise start it), and (6) run the cases that are
// not finished as child processes of this program (`gouge run ...`, at most --jobs at once), or,
// with --slurm, write a job-array script that does the same on a cluster.
#include "sweep.hpp"

#include <fcntl.h>
#include <sched.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <thread>

#include "commands.hpp"
#include "gouge/analysis/json.hpp"
#include "gouge/core/error.hpp"
#include "gouge/core/log.hpp"
#include "gouge/core/version.hpp"
#include "gouge/io/case_config.hpp"
#include "gouge/io/config.hpp"
#include "progress.hpp"

namespace gouge {

namespace {

namespace fs = std::filesystem;
using analysis::Json;
using Clock = std::chrono::steady_clock;

constexpr const char* manifest_name = "sweep.json";
constexpr const char* manifest_kind = "gouge sweep manifest";
constexpr double heartbeat_s = 60.0;

// ---- text helpers ----

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return std::string(s.substr(b, e - b + 1));
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Writes a file whole or not at all (write a temporary, then rename over the old one).
void write_atomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) fail("cannot write '{}'", tmp.string());
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) fail("cannot rename '{}' to '{}': {}", tmp.string(), path.string(), ec.message());
}

std::string shell_quote(const std::string& s) {
  const bool plain = !s.empty() && s.find_first_not_of(
                                       "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                       "0123456789_-+=.,/:@%") == std::string::npos;
  if (plain) return s;
  std::string q = "'";
  for (char ch : s) {
    if (ch == '\'') {
      q += "'\\''";
    } else {
      q += ch;
    }
  }
  return q + "'";
}

std::string join(const std::vector<std::string>& parts, const std::string& sep) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? sep : "") + parts[i];
  return out;
}

// FNV-1a (64 bit) of a text, as 16 hex digits: the fingerprint of a resolved configuration.
std::string fnv1a_hex(std::string_view text) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char ch : text) {
    h ^= ch;
    h *= 1099511628211ull;
  }
  return fmt::format("{:016x}", h);
}

// ---- reading JSON (the manifest and run_summary.json) ----

struct JsonValue {
  enum class Kind { null, boolean, number, string, array, object };
  Kind kind = Kind::null;
  bool boolean = false;
  double number = 0.0;
  std::string text;
  std::vector<JsonValue> items;
  std::vector<std::pair<std::string, JsonValue>> members;

  const JsonValue* get(std::string_view key) const {
    for (const auto& [k, v] : members) {
      if (k == key) return &v;
    }
    return nullptr;
  }
};

// A strict reader of the JSON this program writes (and any other JSON text).
class JsonReader {
 public:
  JsonReader(std::string_view text, std::string source) : s_(text), source_(std::move(source)) {}

  JsonValue document() {
    JsonValue v = value();
    space();
    if (i_ != s_.size()) error("text after the end of the document");
    return v;
  }

 private:
  [[noreturn]] void error(const std::string& what) const {
    fail("{}: not valid JSON at offset {}: {}", source_, i_, what);
  }
  void space() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\n' || s_[i_] == '\r' || s_[i_] == '\t')) ++i_;
  }
  bool take(char ch) {
    space();
    if (i_ < s_.size() && s_[i_] == ch) {
      ++i_;
      return true;
    }
    return false;
  }
  void expect(char ch) {
    if (!take(ch)) error(fmt::format("expected '{}'", ch));
  }
  bool word(std::string_view w) {
    if (s_.substr(i_, w.size()) != w) return false;
    i_ += w.size();
    return true;
  }
  static void append_utf8(std::string& out, std::uint32_t cp) {
    if (cp < 0x80) {
      out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      out += static_cast<char>(0xC0 | (cp >> 6));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += static_cast<char>(0xE0 | (cp >> 12));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (cp >> 18));
      out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }
  std::uint32_t hex4() {
    if (i_ + 4 > s_.size()) error("short \\u escape");
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k) {
      const char c = s_[i_++];
      v <<= 4;
      if (c >= '0' && c <= '9') {
        v |= static_cast<std::uint32_t>(c - '0');
      } else if (c >= 'a' && c <= 'f') {
        v |= static_cast<std::uint32_t>(c - 'a' + 10);
      } else if (c >= 'A' && c <= 'F') {
        v |= static_cast<std::uint32_t>(c - 'A' + 10);
      } else {
        error("bad \\u escape");
      }
    }
    return v;
  }
  std::string string() {
    expect('"');
    std::string out;
    while (true) {
      if (i_ >= s_.size()) error("unterminated string");
      const char c = s_[i_++];
      if (c == '"') return out;
      if (c != '\\') {
        out += c;
        continue;
      }
      if (i_ >= s_.size()) error("unterminated escape");
      const char e = s_[i_++];
      switch (e) {
        case '"':
        case '\\':
        case '/':
          out += e;
          break;
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'n':
          out += '\n';
          break;
        case 'r':
          out += '\r';
          break;
        case 't':
          out += '\t';
          break;
        case 'u': {
          std::uint32_t cp = hex4();
          if (cp >= 0xD800 && cp < 0xDC00 && word("\\u")) {
            const std::uint32_t lo = hex4();
            cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
          }
          append_utf8(out, cp);
          break;
        }
        default:
          error(fmt::format("unknown escape '\\{}'", e));
      }
    }
  }
  JsonValue value() {
    space();
    if (i_ >= s_.size()) error("unexpected end");
    JsonValue v;
    const char c = s_[i_];
    if (c == '{') {
      ++i_;
      v.kind = JsonValue::Kind::object;
      if (take('}')) return v;
      do {
        space();
        std::string key = string();
        expect(':');
        v.members.emplace_back(std::move(key), value());
      } while (take(','));
      expect('}');
    } else if (c == '[') {
      ++i_;
      v.kind = JsonValue::Kind::array;
      if (take(']')) return v;
      do {
        v.items.push_back(value());
      } while (take(','));
      expect(']');
    } else if (c == '"') {
      v.kind = JsonValue::Kind::string;
      v.text = string();
    } else if (word("true")) {
      v.kind = JsonValue::Kind::boolean;
      v.boolean = true;
    } else if (word("false")) {
      v.kind = JsonValue::Kind::boolean;
    } else if (word("null")) {
      v.kind = JsonValue::Kind::null;
    } else {
      const std::size_t start = i_;
      while (i_ < s_.size() && std::strchr("+-0123456789.eE", s_[i_]) != nullptr) ++i_;
      if (i_ == start) error(fmt::format("unexpected '{}'", c));
      const std::string num(s_.substr(start, i_ - start));
      char* end = nullptr;
      v.kind = JsonValue::Kind::number;
      v.number = std::strtod(num.c_str(), &end);
      if (end != num.c_str() + num.size()) error(fmt::format("bad number '{}'", num));
    }
    return v;
  }

  std::string_view s_;
  std::string source_;
  std::size_t i_ = 0;
};

JsonValue read_json(const fs::path& path) {
  const std::string text = read_text(path);
  return JsonReader(text, path.string()).document();
}

std::vector<std::string> string_list(const JsonValue* v) {
  std::vector<std::string> out;
  if (v == nullptr) return out;
  for (const JsonValue& item : v->items) out.push_back(item.text);
  return out;
}

// ---- the cases ----

// One --set: a key and one value (applies to every case) or several (an axis of the sweep).
struct Assignment {
  std::string key;
  std::vector<std::string> values;
};

// Splits the value of --set at its top-level commas: commas inside [..], {..} or quotes belong to
// one TOML value ("[1, 2]", "\"a,b\"").
std::vector<std::string> split_values(const std::string& text, const std::string& assignment) {
  std::vector<std::string> values;
  std::string cur;
  int depth = 0;
  char quote = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    if (quote != 0) {
      cur += ch;
      if (ch == '\\' && quote == '"' && i + 1 < text.size()) {
        cur += text[++i];
      } else if (ch == quote) {
        quote = 0;
      }
      continue;
    }
    if (ch == '"' || ch == '\'') {
      quote = ch;
    } else if (ch == '[' || ch == '{') {
      ++depth;
    } else if ((ch == ']' || ch == '}') && depth > 0) {
      --depth;
    } else if (ch == ',' && depth == 0) {
      values.push_back(trim(cur));
      cur.clear();
      continue;
    }
    cur += ch;
  }
  values.push_back(trim(cur));
  for (const std::string& v : values) {
    if (v.empty())
      fail("--set {}: an empty value in the list (values are separated by single commas)", assignment);
  }
  return values;
}

std::vector<Assignment> parse_assignments(const std::vector<std::string>& overrides) {
  std::vector<Assignment> out;
  for (const std::string& s : overrides) {
    const auto eq = s.find('=');
    if (eq == std::string::npos)
      fail("--set {}: expected section.key=value (or value1,value2,... to sweep)", s);
    Assignment a{trim(std::string_view(s).substr(0, eq)), split_values(s.substr(eq + 1), s)};
    if (a.key.empty()) fail("--set {}: the key is empty", s);
    if (a.values.size() > 1) {
      for (const Assignment& b : out) {
        if (b.key == a.key && b.values.size() > 1)
          fail("--set {}: {} is already swept by another --set", s, a.key);
      }
      for (std::size_t i = 0; i < a.values.size(); ++i) {
        for (std::size_t j = 0; j < i; ++j) {
          if (a.values[i] == a.values[j]) fail("--set {}: the value {} is listed twice", s, a.values[i]);
        }
      }
    }
    out.push_back(std::move(a));
  }
  return out;
}

enum class Status { pending, running, finished, checks_failed, failed, interrupted };

const char* status_name(Status s) {
  switch (s) {
    case Status::pending:
      return "pending";
    case Status::running:
      return "running";
    case Status::finished:
      return "finished";
    case Status::checks_failed:
      return "checks_failed";
    case Status::failed:
      return "failed";
    case Status::interrupted:
      return "interrupted";
  }
  return "?";
}

// How a case's run directory is taken up again.
enum class Start { fresh, overwrite, resume };

struct SweepCase {
  std::size_t index = 0;
  std::string name;                                        // directory name inside the sweep
  std::vector<std::pair<std::string, std::string>> swept;  // (key, value) of every axis
  std::vector<std::string> overrides;                      // key=value, in the order given
  std::string resolved;                                    // resolved configuration (TOML)
  std::string config_hash;                                 // fnv1a_hex(resolved)
  std::optional<std::int64_t> seed;                        // model.seed, when the preset has one
  std::string previous_resolved;    // before the sweep's last `--resume --set` (empty: none)
  std::vector<std::string> extend;  // --set passed to `gouge run --resume` when it goes on with them

  Status status = Status::pending;
  Start start = Start::fresh;
  std::optional<int> exit_status;
  std::string failure;        // why it failed, for the report
  double wall_s = 0.0;        // of its last attempt (recorded by an earlier sweep process, or this one)
  double wall_total_s = 0.0;  // of all its attempts since it last started from scratch
  pid_t pid = -1;
  Clock::time_point started;
  int threads = 0;   // of the running process
  int widen_to = 0;  // > 0: interrupted so as to resume with this many threads
};

std::string swept_text(const SweepCase& c) {
  std::vector<std::string> parts;
  for (const auto& [k, v] : c.swept) parts.push_back(k + "=" + v);
  return join(parts, ", ");
}

// A value as a piece of a directory name: quotes dropped, anything but [A-Za-z0-9.+-_] as '_'.
std::string name_piece(std::string v) {
  if (v.size() >= 2 && (v.front() == '"' || v.front() == '\'') && v.back() == v.front())
    v = v.substr(1, v.size() - 2);
  for (char& ch : v) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ||
                    ch == '.' || ch == '+' || ch == '-' || ch == '_';
    if (!ok) ch = '_';
  }
  return v;
}

std::vector<SweepCase> form_cases(const std::vector<Assignment>& assignments) {
  std::vector<const Assignment*> axes;
  for (const Assignment& a : assignments) {
    if (a.values.size() > 1) axes.push_back(&a);
  }
  // An axis is labelled by the last component of its key, or by the whole key when another axis
  // ends in the same component.
  std::vector<std::string> labels;
  for (const Assignment* a : axes) {
    const std::string last =
        a->key.substr(a->key.rfind('.') == std::string::npos ? 0 : a->key.rfind('.') + 1);
    bool shared = false;
    for (const Assignment* b : axes) {
      if (b != a && b->key.substr(b->key.rfind('.') == std::string::npos ? 0 : b->key.rfind('.') + 1) == last)
        shared = true;
    }
    labels.push_back(shared ? a->key : last);
  }
  std::size_t count = 1;
  for (const Assignment* a : axes) count *= a->values.size();
  std::vector<SweepCase> cases(count);
  for (std::size_t i = 0; i < count; ++i) {
    SweepCase& c = cases[i];
    c.index = i;
    // Mixed-radix digits of i, the first axis the most significant.
    std::vector<std::size_t> pick(axes.size());
    std::size_t rest = i;
    for (std::size_t k = axes.size(); k-- > 0;) {
      pick[k] = rest % axes[k]->values.size();
      rest /= axes[k]->values.size();
    }
    std::vector<std::string> name_parts;
    for (std::size_t k = 0; k < axes.size(); ++k) {
      c.swept.emplace_back(axes[k]->key, axes[k]->values[pick[k]]);
      name_parts.push_back(labels[k] + "=" + name_piece(axes[k]->values[pick[k]]));
    }
    c.name = axes.empty() ? std::string("case") : join(name_parts, ",");
    for (const Assignment& a : assignments) {
      std::string v = a.values.front();
      for (std::size_t k = 0; k < axes.size(); ++k) {
        if (axes[k] == &a) v = a.values[pick[k]];
      }
      c.overrides.push_back(a.key + "=" + v);
    }
  }
  for (std::size_t i = 0; i < cases.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (cases[i].name == cases[j].name)
        fail(
            "cases {} and {} would share the directory name '{}': give values that differ in letters or "
            "digits",
            swept_text(cases[j]), swept_text(cases[i]), cases[i].name);
    }
  }
  return cases;
}

// Resolves and validates one case exactly as `gouge run CONFIG --set ...` does.
void resolve(const std::string& config_path, SweepCase& c) {
  try {
    Config config = Config::from_file(config_path);
    for (const std::string& o : c.overrides) config.apply_override(o);
    const std::unique_ptr<Case> built = build_case(config);
    c.resolved = config.resolved_toml();
    if (config.has("model.seed")) c.seed = config.get_int("model.seed", 0);
  } catch (const Error& e) {
    if (c.swept.empty()) throw;
    fail("case {} ({}): {}", c.name, swept_text(c), e.what());
  }
  c.config_hash = fnv1a_hex(c.resolved);
}

// ---- the state of a case's run directory ----

// The configuration a run directory was started with: its config.toml without the header comment.
std::string recorded_config(const fs::path& dir) {
  std::string text = read_text(dir / "config.toml");
  if (text.rfind("#", 0) == 0) {
    const auto nl = text.find('\n');
    text = nl == std::string::npos ? std::string() : text.substr(nl + 1);
  }
  return text;
}

// run_summary.json, written by `gouge run` as its last act: present and whole means finished.
std::optional<bool> finished_run_passed(const fs::path& dir) {
  const fs::path p = dir / "run_summary.json";
  if (!fs::is_regular_file(p)) return std::nullopt;
  JsonValue v;
  try {
    v = read_json(p);
  } catch (const Error&) {
    return std::nullopt;  // cut short: the run did not finish writing it
  }
  const JsonValue* checks = v.get("checks");
  if (v.get("steps") == nullptr || checks == nullptr) return std::nullopt;
  bool passed = true;
  for (const JsonValue& check : checks->items) {
    const JsonValue* ok = check.get("passed");
    if (ok != nullptr && !ok->boolean) passed = false;
  }
  return passed;
}

// Sets c.status and c.start from what is in its run directory.
void inspect(const fs::path& sweep_dir, SweepCase& c) {
  const fs::path dir = sweep_dir / c.name;
  c.status = Status::pending;
  c.start = Start::fresh;
  if (!fs::exists(dir) || (fs::is_directory(dir) && fs::is_empty(dir))) return;
  if (!fs::is_directory(dir)) fail("case {}: '{}' exists and is not a directory", c.name, dir.string());
  if (!fs::is_regular_file(dir / "config.toml"))
    fail("case {}: '{}' is not empty and holds no config.toml (not a gouge run directory); move it away",
         c.name, dir.string());
  const std::string recorded = recorded_config(dir);
  if (recorded != c.resolved && !c.previous_resolved.empty() && recorded == c.previous_resolved) {
    // Run with the settings before the sweep's last `--resume --set`: it goes on with the new ones.
    if (fs::is_regular_file(dir / "checkpoint.h5")) {
      c.status = Status::interrupted;
      c.start = Start::resume;
      for (const std::string& o : c.overrides) {
        if (is_continuable(o)) c.extend.push_back(o);
      }
    } else {
      logger()->warn("sweep: case {} holds no checkpoint.h5 to go on from: it runs again from the start",
                     c.name);
      c.start = Start::overwrite;
    }
    return;
  }
  if (recorded != c.resolved)
    fail(
        "case {}: {} differs from this sweep's configuration of the case (was the case run with other "
        "settings, or by another version of gouge?); use a new sweep directory",
        c.name, (dir / "config.toml").string());
  if (const std::optional<bool> passed = finished_run_passed(dir)) {
    c.status = *passed ? Status::finished : Status::checks_failed;
  } else if (fs::is_regular_file(dir / "checkpoint.h5")) {
    c.status = Status::interrupted;
    c.start = Start::resume;
  } else {
    c.start = Start::overwrite;  // stopped before its first checkpoint: start it again
  }
}

// ---- the manifest ----

struct Sweep {
  fs::path dir;
  std::string config_path;              // absolute
  std::vector<std::string> overrides;   // as given
  std::vector<std::string> previous;    // the overrides before the last `--resume --set` (or none)
  std::vector<Assignment> assignments;  // parsed
  std::vector<SweepCase> cases;
  SweepOptions options;
  std::string mode;  // "local" or "slurm"
};

fs::path log_path(const Sweep& s, const SweepCase& c) {
  return s.dir / "logs" / (c.name + ".log");
}

void write_manifest(const Sweep& s) {
  Json m = Json::object();
  m["kind"] = manifest_kind;
  m["gouge_version"] = version_string;
  std::vector<std::string> quoted;
  for (const std::string& a : s.options.command_line) quoted.push_back(shell_quote(a));
  m["command_line"] = join(quoted, " ");
  m["config"] = s.config_path;
  m["overrides"] = Json::array();
  for (const std::string& o : s.overrides) m["overrides"].push_back(o);
  if (!s.previous.empty()) {
    m["previous_overrides"] = Json::array();
    for (const std::string& o : s.previous) m["previous_overrides"].push_back(o);
  }
  m["axes"] = Json::array();
  for (const Assignment& a : s.assignments) {
    if (a.values.size() < 2) continue;
    Json axis = Json::object();
    axis["key"] = a.key;
    axis["values"] = Json::array();
    for (const std::string& v : a.values) axis["values"].push_back(v);
    m["axes"].push_back(std::move(axis));
  }
  m["mode"] = s.mode;
  m["threads_per_job"] = s.options.threads_per_job;
  m["progress_every_s"] = s.options.progress_every;
  m["cases"] = Json::array();
  for (const SweepCase& c : s.cases) {
    Json j = Json::object();
    j["index"] = c.index;
    j["name"] = c.name;
    j["dir"] = c.name;
    j["swept"] = Json::object();
    for (const auto& [k, v] : c.swept) j["swept"][k] = v;
    j["overrides"] = Json::array();
    for (const std::string& o : c.overrides) j["overrides"].push_back(o);
    j["seed"] = c.seed ? Json(*c.seed) : Json();
    j["config_hash"] = c.config_hash;
    j["status"] = status_name(c.status);
    j["exit_status"] = c.exit_status ? Json(*c.exit_status) : Json();
    if (!c.failure.empty()) j["failure"] = c.failure;
    j["log"] = (fs::path("logs") / (c.name + ".log")).string();
    if (c.wall_s > 0.0) j["wall_time_s"] = c.wall_s;
    if (c.wall_total_s > 0.0) j["wall_time_total_s"] = c.wall_total_s;
    if (c.threads > 0) j["threads"] = c.threads;  // of its last process in this sweep
    m["cases"].push_back(std::move(j));
  }
  write_atomically(s.dir / manifest_name, m.dump() + "\n");
}

// Refuses to go on in a directory whose manifest records another sweep.
void check_manifest(const Sweep& s, const JsonValue& m) {
  const fs::path path = s.dir / manifest_name;
  const JsonValue* kind = m.get("kind");
  if (kind == nullptr || kind->text != manifest_kind) fail("{} is not a gouge sweep manifest", path.string());
  const JsonValue* cases = m.get("cases");
  const std::vector<std::string> recorded = string_list(m.get("overrides"));
  const std::string hint = "; give the same CONFIG and --set as before (or --resume alone), or a new -o DIR";
  if (recorded != s.overrides) {
    fail("{} records another sweep: --set {} there, --set {} now{}", path.string(),
         recorded.empty() ? "(none)" : join(recorded, " --set "),
         s.overrides.empty() ? "(none)" : join(s.overrides, " --set "), hint);
  }
  if (cases == nullptr || cases->items.size() != s.cases.size())
    fail("{} records {} cases, this sweep has {}{}", path.string(), cases ? cases->items.size() : 0,
         s.cases.size(), hint);
  for (std::size_t i = 0; i < s.cases.size(); ++i) {
    const JsonValue& r = cases->items[i];
    const SweepCase& c = s.cases[i];
    const JsonValue* name = r.get("name");
    const JsonValue* hash = r.get("config_hash");
    if (name == nullptr || name->text != c.name || string_list(r.get("overrides")) != c.overrides)
      fail("{}: case {} is '{}' there, '{}' now{}", path.string(), i, name ? name->text : "?", c.name, hint);
    if (hash == nullptr || hash->text != c.config_hash) {
      const JsonValue* config = m.get("config");
      fail(
          "case {}: its resolved configuration differs from the one in {} (config {} then, {} now: was the "
          "file edited, or gouge's defaults changed?){}",
          c.name, path.string(), config ? config->text : "?", s.config_path, hint);
    }
  }
}

// Holds an exclusive lock on DIR/.sweep.lock while this process works on the sweep.
class DirectoryLock {
 public:
  explicit DirectoryLock(const fs::path& dir) {
    const std::string path = (dir / ".sweep.lock").string();
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) fail("cannot open '{}': {}", path, std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      fail("another gouge sweep is working in '{}' (it holds {})", dir.string(), path);
    }
  }
  ~DirectoryLock() { ::close(fd_); }
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

// ---- running the cases ----

volatile std::sig_atomic_t stop_signal = 0;
extern "C" void on_sweep_signal(int sig) {
  stop_signal = sig;
}

// SIGINT and SIGTERM set stop_signal (without SA_RESTART) while the sweep runs its cases.
class SignalCatcher {
 public:
  SignalCatcher() {
    struct sigaction sa {};
    sa.sa_handler = on_sweep_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~SignalCatcher() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  SignalCatcher(const SignalCatcher&) = delete;
  SignalCatcher& operator=(const SignalCatcher&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

fs::path self_executable() {
  std::error_code ec;
  fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) fail("cannot find this program's path (/proc/self/exe): {}", ec.message());
  return p;
}

int available_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

std::vector<std::string> run_arguments(const Sweep& s, const SweepCase& c, const std::string& exe) {
  const std::string dir = (s.dir / c.name).string();
  const std::string threads = std::to_string(c.threads > 0 ? c.threads : s.options.threads_per_job);
  const std::string every = fmt::format("{}", s.options.progress_every);
  std::vector<std::string> args = {exe, "run"};
  if (c.start == Start::resume) {
    args.insert(args.end(), {"--resume", dir});
  } else {
    args.insert(args.end(), {s.config_path, "-o", dir});
  }
  args.insert(args.end(), {"--threads", threads, "--progress-every", every});
  if (c.start == Start::resume) {
    for (const std::string& o : c.extend) args.insert(args.end(), {"--set", o});
    return args;
  }
  for (const std::string& o : c.overrides) {
    args.push_back("--set");
    args.push_back(o);
  }
  if (c.start == Start::overwrite) args.push_back("--overwrite");
  return args;
}

// Starts `gouge run` for a case with stdout and stderr appended to its log file.
pid_t spawn(const Sweep& s, const SweepCase& c, const std::string& exe) {
  const std::vector<std::string> args = run_arguments(s, c, exe);
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const std::string log = log_path(s, c).string();
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) fail("cannot open '{}': {}", log, std::strerror(errno));
  std::vector<std::string> quoted;
  for (const std::string& a : args) quoted.push_back(shell_quote(a));
  const std::string header = fmt::format("# gouge sweep: {}\n", join(quoted, " "));
  if (::write(fd, header.data(), header.size()) < 0) {
    ::close(fd);
    fail("cannot write '{}': {}", log, std::strerror(errno));
  }
  const int null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fd);
    if (null_fd >= 0) ::close(null_fd);
    fail("cannot start case {}: fork failed: {}", c.name, std::strerror(errno));
  }
  if (pid == 0) {
    // The child: only async-signal-safe calls until exec.
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    sigemptyset(&dfl.sa_mask);
    sigaction(SIGINT, &dfl, nullptr);
    sigaction(SIGTERM, &dfl, nullptr);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    if (null_fd >= 0) ::dup2(null_fd, STDIN_FILENO);
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    ::execv("/proc/self/exe", argv.data());
    const char msg[] = "gouge sweep: cannot execute /proc/self/exe\n";
    [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, msg, sizeof(msg) - 1);
    ::_exit(127);
  }
  ::close(fd);
  if (null_fd >= 0) ::close(null_fd);
  return pid;
}

// The last progress line (with "ETA") of a running case's log, without its level prefix.
std::string last_progress(const fs::path& log) {
  std::ifstream in(log, std::ios::binary);
  if (!in) return {};
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  const std::streamoff from = std::max<std::streamoff>(0, size - 4096);
  in.seekg(from);
  std::string tail(static_cast<std::size_t>(size - from), '\0');
  in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
  std::string found;
  std::istringstream lines(tail);
  for (std::string line; std::getline(lines, line);) {
    const auto cr = line.rfind('\r');
    if (cr != std::string::npos) line = line.substr(cr + 1);
    if (line.find("ETA") != std::string::npos) found = line;
  }
  const auto bracket = found.find("] ");
  if (found.rfind("[info]", 0) == 0 && bracket != std::string::npos) found = found.substr(bracket + 2);
  return trim(found);
}

// The fraction of its steps a running case has done, from its last progress line ("step i/n
// (p%)"); negative if there is none yet (it is still being set up).
double progress_fraction(const fs::path& log) {
  const std::string p = last_progress(log);
  const auto close = p.find("%)");
  if (close == std::string::npos) return -1.0;
  const auto open = p.rfind('(', close);
  if (open == std::string::npos) return -1.0;
  try {
    return std::stod(p.substr(open + 1, close - open - 1)) / 100.0;
  } catch (const std::exception&) {
    return -1.0;
  }
}

// The last error message in a case's log ("gouge: error: ..." or "[error] ..."), for the report.
std::string last_error(const fs::path& log) {
  std::ifstream in(log, std::ios::binary);
  std::string found;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("gouge: error: ", 0) == 0 || line.rfind("gouge: internal error: ", 0) == 0 ||
        line.rfind("[error] ", 0) == 0)
      found = line;
  }
  return trim(found);
}

void log_progress(const Sweep& s, bool details) {
  std::size_t done = 0, pending = 0, failed = 0;
  std::vector<std::string> running;
  const auto now = Clock::now();
  for (const SweepCase& c : s.cases) {
    switch (c.status) {
      case Status::finished:
      case Status::checks_failed:
        ++done;
        break;
      case Status::running: {
        std::string r = c.name;
        if (details) {
          const double el = std::chrono::duration<double>(now - c.started).count();
          const std::string p = last_progress(log_path(s, c));
          r += fmt::format(" ({}{}{})", format_duration(el), p.empty() ? "" : ": ", p);
        }
        running.push_back(r);
        break;
      }
      case Status::failed:
        ++failed;
        break;
      case Status::pending:
      case Status::interrupted:
        ++pending;
        break;
    }
  }
  logger()->info("sweep: {}/{} done, {} running{}{}, {} pending{}", done, s.cases.size(), running.size(),
                 running.empty() ? "" : ": ", join(running, "; "), pending,
                 failed ? fmt::format(", {} failed", failed) : std::string());
}

void finish_case(const Sweep& s, SweepCase& c, int raw, bool stopping) {
  c.pid = -1;
  c.wall_s = std::chrono::duration<double>(Clock::now() - c.started).count();
  c.wall_total_s += c.wall_s;
  const std::string log = log_path(s, c).string();
  if (WIFEXITED(raw)) {
    const int code = WEXITSTATUS(raw);
    c.exit_status = code;
    const fs::path dir = s.dir / c.name;
    const std::optional<bool> passed = finished_run_passed(dir);
    if ((code == 0 || code == 3) && passed) {
      c.status = *passed ? Status::finished : Status::checks_failed;
      c.failure = *passed ? "" : "finished, but some of its checks failed (run_summary.json)";
    } else if (code == 130) {
      c.status = Status::interrupted;
      c.failure = "interrupted; it wrote a checkpoint and resumes from it";
    } else {
      c.status = Status::failed;
      const std::string why = last_error(log);
      c.failure = fmt::format("exit status {}{}{}", code, why.empty() ? "" : ": ", why);
    }
  } else if (WIFSIGNALED(raw)) {
    c.exit_status = 128 + WTERMSIG(raw);
    c.status = stopping ? Status::interrupted : Status::failed;
    c.failure = fmt::format("killed by signal {}", WTERMSIG(raw));
  }
  switch (c.status) {
    case Status::finished:
      logger()->info("sweep: case {} finished in {}", c.name, format_duration(c.wall_s));
      break;
    case Status::checks_failed:
      logger()->warn("sweep: case {} finished in {}, but some of its checks failed: see {}", c.name,
                     format_duration(c.wall_s), (s.dir / c.name / "run_summary.json").string());
      break;
    case Status::interrupted:
      logger()->warn("sweep: case {} stopped ({}); log {}", c.name, c.failure, log);
      break;
    default:
      logger()->error("sweep: case {} failed ({}); log {}", c.name, c.failure, log);
  }
}

// Widening: once no case is left to start, the cores of the finished cases go to those still
// running. Each is interrupted (SIGINT: it writes a checkpoint and exits with status 130) and
// resumed at once with cores / running threads, if it is stepping (it has a progress line) and
// has done at most this fraction of its steps (near its end the restart would not pay).
constexpr double widen_max_progress = 0.9;
constexpr double widen_check_s = 5.0;  // how often the running cases' progress is looked at (at most)

// Runs every case that is not finished, at most `jobs` at once. Returns the exit status.
int run_local(Sweep& s, int jobs) {
  const std::string exe = self_executable().string();
  fs::create_directories(s.dir / "logs");
  std::vector<std::size_t> queue;
  for (const SweepCase& c : s.cases) {
    if (c.status == Status::pending || c.status == Status::interrupted) queue.push_back(c.index);
  }
  std::size_t next = 0;
  std::vector<std::size_t> running;
  bool forwarded = false;
  stop_signal = 0;
  const SignalCatcher catcher;
  auto last_heartbeat = Clock::now();
  auto last_widen_check = Clock::now();
  // The cores the sweep uses when every slot is busy (no more than this process may use).
  const int cores = std::min(jobs * s.options.threads_per_job, available_cores());
  while (next < queue.size() || !running.empty()) {
    const bool stopping = stop_signal != 0;
    if (stopping && !forwarded) {
      forwarded = true;
      const int sig = stop_signal;
      logger()->warn(
          "sweep: {} received: passing it to {} running case{} (they write a checkpoint and stop); "
          "{} not started",
          sig == SIGINT ? "SIGINT" : "SIGTERM", running.size(), running.size() == 1 ? "" : "s",
          queue.size() - next);
      for (std::size_t i : running) ::kill(s.cases[i].pid, sig);
    }
    bool changed = false;
    while (!stopping && running.size() < static_cast<std::size_t>(jobs) && next < queue.size()) {
      SweepCase& c = s.cases[queue[next++]];
      c.started = Clock::now();
      c.threads = s.options.threads_per_job;
      // The last case to start, with slots to spare (a sweep resumed with fewer cases left than
      // slots): it starts with its share of the cores rather than being widened later.
      if (!s.options.fixed_threads && next == queue.size() &&
          running.size() + 1 < static_cast<std::size_t>(jobs))
        c.threads = std::max(c.threads, cores / static_cast<int>(running.size() + 1));
      c.widen_to = 0;
      c.pid = spawn(s, c, exe);
      c.status = Status::running;
      c.exit_status.reset();
      c.failure.clear();
      running.push_back(c.index);
      logger()->info(
          "sweep: case {} {}{} (pid {}, log {})", c.name,
          c.start == Start::resume ? "resumes from its checkpoint" : "starts",
          c.threads != s.options.threads_per_job ? fmt::format(" with {} threads", c.threads) : std::string(),
          c.pid, log_path(s, c).string());
      changed = true;
    }
    for (auto it = running.begin(); it != running.end();) {
      SweepCase& c = s.cases[*it];
      int raw = 0;
      const pid_t r = ::waitpid(c.pid, &raw, WNOHANG);
      if (r == c.pid && c.widen_to > 0 && stop_signal == 0 && WIFEXITED(raw) && WEXITSTATUS(raw) == 130) {
        // Interrupted to be widened: it goes on from its checkpoint with more threads (its wall
        // time still counts from its first start).
        c.threads = c.widen_to;
        c.widen_to = 0;
        c.start = Start::resume;
        c.pid = spawn(s, c, exe);
        logger()->info("sweep: case {} resumes from its checkpoint with {} threads (pid {})", c.name,
                       c.threads, c.pid);
        changed = true;
        ++it;
      } else if (r == c.pid) {
        c.widen_to = 0;
        finish_case(s, c, raw, stop_signal != 0);
        it = running.erase(it);
        changed = true;
      } else {
        ++it;
      }
    }
    if (!s.options.fixed_threads && stop_signal == 0 && next == queue.size() && !running.empty() &&
        running.size() < static_cast<std::size_t>(jobs) &&
        std::chrono::duration<double>(Clock::now() - last_widen_check).count() >=
            std::min(widen_check_s, s.options.progress_every)) {
      last_widen_check = Clock::now();
      const int share = cores / static_cast<int>(running.size());
      int used = 0;
      for (std::size_t i : running)
        used += s.cases[i].widen_to > 0 ? s.cases[i].widen_to : s.cases[i].threads;
      for (std::size_t i : running) {
        SweepCase& c = s.cases[i];
        if (c.widen_to > 0 || c.threads >= share) continue;
        const double done = progress_fraction(log_path(s, c));
        if (done < 0.0 || done > widen_max_progress) continue;
        logger()->info(
            "sweep: {} of {} cores idle: case {} ({:.0f}% done) writes a checkpoint and resumes with {} "
            "threads",
            std::max(0, cores - used), cores, c.name, 100.0 * done, share);
        used += share - c.threads;
        c.widen_to = share;
        ::kill(c.pid, SIGINT);
        changed = true;
      }
    }
    const bool heartbeat =
        std::chrono::duration<double>(Clock::now() - last_heartbeat).count() >= heartbeat_s;
    if (changed || heartbeat) {
      write_manifest(s);
      log_progress(s, heartbeat);
      last_heartbeat = Clock::now();
    }
    if (stop_signal != 0 && running.empty()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  write_manifest(s);

  std::size_t good = 0;
  std::vector<const SweepCase*> bad;
  for (const SweepCase& c : s.cases) {
    if (c.status == Status::finished) {
      ++good;
    } else {
      bad.push_back(&c);
    }
  }
  if (stop_signal != 0) {
    logger()->warn("sweep interrupted: {} of {} cases finished; continue with: gouge sweep --resume {}", good,
                   s.cases.size(), s.dir.string());
    return 130;
  }
  for (const SweepCase* c : bad) {
    logger()->error("sweep: case {} {}: {}; log {}", c->name, status_name(c->status),
                    c->failure.empty() ? "see its run directory" : c->failure, log_path(s, *c).string());
  }
  if (!bad.empty()) {
    logger()->error("sweep: {} of {} cases did not finish cleanly (details in {})", bad.size(),
                    s.cases.size(), (s.dir / manifest_name).string());
    return 1;
  }
  logger()->info("sweep: all {} cases finished; analyse them with: gouge analyze {}", s.cases.size(),
                 s.dir.string());
  return 0;
}

// ---- --slurm ----

void write_slurm(Sweep& s) {
  const std::string exe = self_executable().string();
  fs::create_directories(s.dir / "logs");
  for (const SweepCase& c : s.cases) {
    const fs::path dir = s.dir / c.name;
    if (fs::exists(dir / "config.toml")) continue;  // already there (checked by inspect)
    fs::create_directories(dir);
    write_atomically(dir / "config.toml",
                     fmt::format("# resolved configuration written by gouge {} from {}\n{}", version_string,
                                 s.config_path, c.resolved));
  }
  const int t = s.options.threads_per_job;
  std::vector<std::string> quoted;
  for (const std::string& a : s.options.command_line) quoted.push_back(shell_quote(a));
  std::string script;
  script += "#!/bin/bash\n";
  script += fmt::format("# A Slurm job array, one case of the sweep per array task; written by gouge {}:\n",
                        version_string);
  script += fmt::format("#   {}\n", join(quoted, " "));
  script +=
      "# Submit with `sbatch` (add --time, --partition, ... as your cluster needs). A task whose case has\n";
  script +=
      "# finished exits at once, one with a checkpoint resumes from it: submit again to complete a sweep.\n";
  script +=
      "# Slurm sends SIGTERM 5 minutes before the time limit; gouge then writes a checkpoint and stops.\n";
  script += "#SBATCH --job-name=gouge-sweep\n";
  script += fmt::format("#SBATCH --array=0-{}\n", s.cases.size() - 1);
  script += "#SBATCH --ntasks=1\n";
  script += fmt::format("#SBATCH --cpus-per-task={}\n", t);
  script += fmt::format("#SBATCH --output={}/slurm-%A_%a.log\n", (s.dir / "logs").string());
  script += "#SBATCH --signal=B:TERM@300\n";
  script += "set -euo pipefail\n";
  script += fmt::format("GOUGE={}\n", shell_quote(exe));
  script += fmt::format("SWEEP={}\n", shell_quote(s.dir.string()));
  script += "CASES=(\n";
  for (const SweepCase& c : s.cases) script += fmt::format("  {}  # {}\n", shell_quote(c.name), c.index);
  script += ")\n";
  script += "case_dir=\"$SWEEP/${CASES[$SLURM_ARRAY_TASK_ID]}\"\n";
  script += fmt::format("threads=\"${{SLURM_CPUS_PER_TASK:-{}}}\"\n", t);
  script += "export OMP_NUM_THREADS=\"$threads\"\n";
  script += fmt::format("every={}  # wall seconds between progress lines\n", s.options.progress_every);
  script += "if [ -f \"$case_dir/run_summary.json\" ]; then\n";
  script += "  echo \"gouge sweep: $case_dir has finished\"\n";
  script += "elif [ -f \"$case_dir/checkpoint.h5\" ]; then\n";
  script +=
      "  exec \"$GOUGE\" run --resume \"$case_dir\" --threads \"$threads\" --progress-every \"$every\"\n";
  script += "else\n";
  script +=
      "  exec \"$GOUGE\" run \"$case_dir/config.toml\" -o \"$case_dir\" --overwrite --threads \"$threads\" "
      "--progress-every \"$every\"\n";
  script += "fi\n";
  const fs::path path = s.dir / "sweep.slurm";
  write_atomically(path, script);
  fs::permissions(path, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                  fs::perm_options::add);
  write_manifest(s);
  logger()->info("sweep: wrote {} ({} cases, array 0-{}, {} CPU{} per task) and each case's config.toml",
                 path.string(), s.cases.size(), s.cases.size() - 1, t, t == 1 ? "" : "s");
  fmt::print("submit with:            sbatch {}\n", shell_quote(path.string()));
  fmt::print("when the tasks are done: gouge analyze {}\n", shell_quote(s.dir.string()));
}

}  // namespace

int command_sweep(const SweepOptions& o) {
  if (o.output_dir.empty()) fail("gouge sweep: give the sweep directory with -o DIR");
  Sweep s;
  s.options = o;
  std::vector<std::string> extension;  // --resume DIR --set key=value (continuable keys only)
  s.dir = fs::absolute(o.output_dir).lexically_normal();
  if (s.dir.filename().empty()) s.dir = s.dir.parent_path();  // "runs/sweep/"
  s.mode = o.slurm ? "slurm" : "local";
  const fs::path manifest = s.dir / manifest_name;
  std::optional<JsonValue> recorded;
  if (fs::exists(manifest)) recorded = read_json(manifest);
  if (o.resume && !recorded)
    fail("--resume: {} not found ('{}' is not a sweep directory)", manifest.string(), s.dir.string());
  if (s.options.threads_per_job == 0) {
    const JsonValue* t = recorded ? recorded->get("threads_per_job") : nullptr;
    s.options.threads_per_job = t != nullptr && t->number >= 1.0 ? static_cast<int>(t->number) : 1;
  }
  if (s.options.threads_per_job < 1) fail("--threads-per-job {}: must be >= 1", s.options.threads_per_job);
  if (s.options.progress_every == 0.0) {
    const JsonValue* e = recorded ? recorded->get("progress_every_s") : nullptr;
    s.options.progress_every = e != nullptr && e->number >= 0.1 ? e->number : 10.0;
  }
  if (o.config_path.empty()) {
    if (!recorded) fail("gouge sweep: give CONFIG (or --resume to continue the sweep in {})", s.dir.string());
    const JsonValue* config = recorded->get("config");
    if (config == nullptr) fail("{}: no \"config\" recorded", manifest.string());
    s.config_path = config->text;
    s.overrides = string_list(recorded->get("overrides"));
    s.previous = string_list(recorded->get("previous_overrides"));
    // `--resume DIR --set key=value` for a continuable key: the cases go on with the new value (a
    // finished case is extended, as `gouge run --resume CASE --set key=value` does).
    if (!o.overrides.empty()) extension = o.overrides;
  } else {
    s.config_path = fs::absolute(o.config_path).lexically_normal().string();
    s.overrides = o.overrides;
  }
  if (!fs::is_regular_file(s.config_path)) fail("configuration file '{}' not found", s.config_path);
  if (!recorded && fs::exists(s.dir) && !(fs::is_directory(s.dir) && fs::is_empty(s.dir)))
    fail("'{}' exists and is not a sweep directory (no {}): choose a new directory", s.dir.string(),
         manifest_name);

  std::vector<std::string> extended = s.overrides;  // the overrides once the extension is applied
  for (const std::string& e : extension) {
    const auto eq = e.find('=');
    const std::string key = eq == std::string::npos ? std::string() : trim(std::string_view(e).substr(0, eq));
    if (!is_continuable(e)) {
      fail(
          "--resume without CONFIG continues the sweep as recorded in {}: --set {} is not allowed with it "
          "(only {} may change when a sweep goes on)",
          manifest.string(), e, join(continuable_keys, ", "));
    }
    if (split_values(e.substr(eq + 1), e).size() != 1)
      fail("--set {}: a sweep that goes on takes one value of {}, not a list", e, key);
    const std::string assignment = key + "=" + trim(std::string_view(e).substr(eq + 1));
    bool replaced = false;
    for (std::string& r : extended) {
      const auto req = r.find('=');
      if (trim(std::string_view(r).substr(0, req)) != key) continue;
      if (split_values(r.substr(req + 1), r).size() != 1)
        fail("--set {}: {} is an axis of this sweep ({}); it cannot be set when the sweep goes on", e, key,
             r);
      r = assignment;
      replaced = true;
    }
    if (!replaced) extended.push_back(assignment);
  }
  if (!extension.empty() && o.slurm)
    fail(
        "--slurm with --resume --set: a Slurm sweep cannot go on with new settings; extend each case with "
        "`gouge run --resume CASE --set {}` in a job, or run the sweep locally",
        join(extension, " --set "));

  // Every case resolved and validated before anything is written or started.
  if (extended != s.overrides) s.previous = s.overrides;  // as recorded, checked against the manifest below
  s.assignments = parse_assignments(s.overrides);
  s.cases = form_cases(s.assignments);
  const auto axes = std::count_if(s.assignments.begin(), s.assignments.end(),
                                  [](const Assignment& a) { return a.values.size() > 1; });
  logger()->info(
      "sweep: {} case{} from {}{}", s.cases.size(), s.cases.size() == 1 ? "" : "s", s.config_path,
      axes > 1 ? fmt::format(" (every combination of the values of {} keys)", axes) : std::string());
  for (SweepCase& c : s.cases) resolve(s.config_path, c);

  fs::create_directories(s.dir);
  const DirectoryLock lock(s.dir);
  if (recorded) check_manifest(s, *recorded);
  if (!extension.empty() && extended == s.overrides)
    logger()->info("sweep: --set {} is already the sweep's setting", join(extension, " --set "));
  s.overrides = extended;
  if (!s.previous.empty() && s.previous != s.overrides) {
    // Each case as it was before the last `--resume --set`, to recognise the run directories that
    // have not gone on with the new settings yet.
    std::vector<SweepCase> before = form_cases(parse_assignments(s.previous));
    for (SweepCase& c : before) resolve(s.config_path, c);
    s.assignments = parse_assignments(s.overrides);
    std::vector<SweepCase> now = form_cases(s.assignments);
    if (now.size() != before.size()) fail("internal: the sweep's cases changed with --resume --set");
    for (std::size_t i = 0; i < now.size(); ++i) {
      if (now[i].name != before[i].name)
        fail("internal: case {} is named {} then, {} now", i, before[i].name, now[i].name);
      resolve(s.config_path, now[i]);
      now[i].previous_resolved = before[i].resolved;
    }
    s.cases = std::move(now);
  } else {
    s.previous.clear();
  }
  for (SweepCase& c : s.cases) inspect(s.dir, c);
  // The wall times recorded by earlier sweep processes; a case that starts from scratch again
  // counts from zero.
  if (const JsonValue* cases = recorded ? recorded->get("cases") : nullptr) {
    for (std::size_t i = 0; i < s.cases.size() && i < cases->items.size(); ++i) {
      SweepCase& c = s.cases[i];
      if (c.start != Start::resume && c.status != Status::finished && c.status != Status::checks_failed)
        continue;
      const JsonValue* last = cases->items[i].get("wall_time_s");
      const JsonValue* total = cases->items[i].get("wall_time_total_s");
      if (last != nullptr) c.wall_s = last->number;
      c.wall_total_s = total != nullptr ? total->number : c.wall_s;
    }
  }
  if (!log_to_file((s.dir / "sweep.log").string(), true))
    fail("cannot write '{}'", (s.dir / "sweep.log").string());
  struct CloseLogs {
    ~CloseLogs() { close_log_files(); }
  } close_logs;
  logger()->info("gouge {} sweep in {}: {}", version_string, s.dir.string(), join(o.command_line, " "));
  std::size_t finished = 0, resumable = 0, fresh = 0;
  for (const SweepCase& c : s.cases) {
    if (c.status == Status::finished || c.status == Status::checks_failed) {
      ++finished;
    } else if (c.start == Start::resume) {
      ++resumable;
    } else {
      ++fresh;
    }
    logger()->info(
        "sweep: case {} {}: {}{}{}", c.index, c.name, status_name(c.status),
        c.seed ? fmt::format(", seed {}", *c.seed) : std::string(),
        c.extend.empty() ? std::string() : fmt::format(", goes on with --set {}", join(c.extend, " --set ")));
  }
  if (o.slurm) {
    write_slurm(s);
    return 0;
  }
  const int t = s.options.threads_per_job;
  const int jobs = o.jobs > 0 ? o.jobs : std::max(1, available_cores() / t);
  logger()->info("sweep: {} finished, {} to resume, {} to start; {} at once, {} thread{} each", finished,
                 resumable, fresh, jobs, t, t == 1 ? "" : "s");
  write_manifest(s);
  return run_local(s, jobs);
}

}  // namespace gouge
