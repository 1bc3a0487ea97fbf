#include "gouge/analysis/json.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>

#include "gouge/core/error.hpp"

namespace gouge::analysis {

namespace {

void append_string(std::string& out, const std::string& s) {
  out += '"';
  for (char ch : s) {
    switch (ch) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(ch) < 0x20) {
          out += fmt::format("\\u{:04x}", static_cast<unsigned>(static_cast<unsigned char>(ch)));
        } else {
          out += ch;
        }
    }
  }
  out += '"';
}

void newline(std::string& out, int indent, int depth) {
  if (indent <= 0) return;
  out += '\n';
  out.append(static_cast<std::size_t>(indent * depth), ' ');
}

}  // namespace

Json Json::quantity(double v, std::string_view unit) {
  Json j = object();
  j["value"] = v;
  j["unit"] = unit;
  return j;
}

Json Json::numbers(const std::vector<double>& v) {
  Array a;
  a.reserve(v.size());
  for (double x : v) a.emplace_back(x);
  return Json(std::move(a));
}

Json& Json::operator[](std::string_view key) {
  if (is_null()) value_ = Object{};
  Object* o = std::get_if<Object>(&value_);
  if (!o) fail("json: indexing a value that is not an object with '{}'", key);
  for (auto& [k, v] : *o) {
    if (k == key) return v;
  }
  o->emplace_back(std::string(key), Json());
  return o->back().second;
}

const Json* Json::find(std::string_view key) const {
  const Object* o = std::get_if<Object>(&value_);
  if (!o) return nullptr;
  for (const auto& [k, v] : *o) {
    if (k == key) return &v;
  }
  return nullptr;
}

const Json::Object& Json::items() const {
  const Object* o = std::get_if<Object>(&value_);
  if (!o) fail("json: the value is not an object");
  return *o;
}

void Json::push_back(Json v) {
  if (is_null()) value_ = Array{};
  Array* a = std::get_if<Array>(&value_);
  if (!a) fail("json: appending to a value that is not an array");
  a->push_back(std::move(v));
}

double Json::as_double() const {
  if (const double* d = std::get_if<double>(&value_)) return *d;
  if (const std::int64_t* i = std::get_if<std::int64_t>(&value_)) return static_cast<double>(*i);
  if (is_null()) return std::nan("");
  fail("json: the value is not a number");
}

const std::string& Json::as_string() const {
  const std::string* s = std::get_if<std::string>(&value_);
  if (!s) fail("json: the value is not a string");
  return *s;
}

std::string Json::dump(int indent) const {
  std::string out;
  dump_to(out, indent, 0);
  out += '\n';
  return out;
}

void Json::dump_to(std::string& out, int indent, int depth) const {
  if (is_null()) {
    out += "null";
  } else if (const bool* b = std::get_if<bool>(&value_)) {
    out += *b ? "true" : "false";
  } else if (const double* d = std::get_if<double>(&value_)) {
    if (!std::isfinite(*d)) {
      out += "null";
    } else if (*d == std::floor(*d) && std::abs(*d) < 1e15) {
      out += fmt::format("{:.1f}", *d);
    } else {
      out += fmt::format("{:.17g}", *d);
    }
  } else if (const std::int64_t* i = std::get_if<std::int64_t>(&value_)) {
    out += fmt::format("{}", *i);
  } else if (const std::string* s = std::get_if<std::string>(&value_)) {
    append_string(out, *s);
  } else if (const Array* a = std::get_if<Array>(&value_)) {
    // Arrays of plain numbers stay on one line.
    bool flat = true;
    for (const Json& v : *a) flat = flat && !v.is_object() && !v.is_array();
    out += '[';
    for (std::size_t k = 0; k < a->size(); ++k) {
      if (k) out += flat ? ", " : ",";
      if (!flat) newline(out, indent, depth + 1);
      (*a)[k].dump_to(out, indent, depth + 1);
    }
    if (!flat && !a->empty()) newline(out, indent, depth);
    out += ']';
  } else if (const Object* o = std::get_if<Object>(&value_)) {
    out += '{';
    // {"value": ..., "unit": ...} and other small leaf objects stay on one line.
    bool leaf = o->size() <= 4;
    for (const auto& kv : *o) leaf = leaf && !kv.second.is_object() && !kv.second.is_array();
    for (std::size_t k = 0; k < o->size(); ++k) {
      if (k) out += leaf ? ", " : ",";
      if (!leaf) newline(out, indent, depth + 1);
      append_string(out, (*o)[k].first);
      out += ": ";
      (*o)[k].second.dump_to(out, indent, depth + 1);
    }
    if (!leaf && !o->empty()) newline(out, indent, depth);
    out += '}';
  }
}

void write_text_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) fail("cannot open '{}' for writing", path);
  out << text;
  out.close();
  if (!out) fail("cannot write '{}'", path);
}

}  // namespace gouge::analysis
