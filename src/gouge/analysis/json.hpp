// A small JSON document builder for summary.json: null, booleans, numbers, strings, arrays and
// objects whose keys keep the order they were added in. Non-finite numbers are written as null
// (JSON has no NaN). Numbers are written with 17 significant digits, so they read back exactly.
//
//   Json s = Json::object();
//   s["friction"]["median"] = Json::quantity(0.41, "1");   // {"value": 0.41, "unit": "1"}
//   write_text_file("summary.json", s.dump());
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace gouge::analysis {

class Json {
 public:
  using Array = std::vector<Json>;
  using Object = std::vector<std::pair<std::string, Json>>;

  Json() = default;  // null
  Json(std::nullptr_t) {}
  Json(bool b) : value_(b) {}
  Json(double d) : value_(d) {}
  Json(int i) : value_(static_cast<std::int64_t>(i)) {}
  Json(std::int64_t i) : value_(i) {}
  Json(std::size_t i) : value_(static_cast<std::int64_t>(i)) {}
  Json(const char* s) : value_(std::string(s)) {}
  Json(std::string s) : value_(std::move(s)) {}
  Json(std::string_view s) : value_(std::string(s)) {}
  Json(Array a) : value_(std::move(a)) {}

  static Json object() {
    Json j;
    j.value_ = Object{};
    return j;
  }
  static Json array() { return Json(Array{}); }
  // {"value": v, "unit": unit}: how summary.json gives every scalar.
  static Json quantity(double v, std::string_view unit);
  static Json count(std::size_t n) { return quantity(static_cast<double>(n), ""); }
  static Json numbers(const std::vector<double>& v);

  bool is_object() const { return std::holds_alternative<Object>(value_); }
  bool is_array() const { return std::holds_alternative<Array>(value_); }
  bool is_null() const { return std::holds_alternative<std::monostate>(value_); }

  // Object access: adds the key (null) if absent; a null value becomes an object.
  Json& operator[](std::string_view key);
  // Object lookup without insertion; nullptr if absent or not an object.
  const Json* find(std::string_view key) const;
  const Object& items() const;
  // Array append; a null value becomes an array.
  void push_back(Json v);

  // Numbers and strings (a gouge::Error if of another kind).
  double as_double() const;
  const std::string& as_string() const;

  std::string dump(int indent = 2) const;

 private:
  void dump_to(std::string& out, int indent, int depth) const;
  std::variant<std::monostate, bool, double, std::int64_t, std::string, Array, Object> value_;
};

// Writes `text` to `path`, replacing the file (a gouge::Error names the file if that fails).
void write_text_file(const std::string& path, const std::string& text);

}  // namespace gouge::analysis
