// The JSON value tree: construction, access, and writing it back as text.

#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/json.h"

namespace lmm {

namespace {

[[noreturn]] void wrong_type(const char* wanted) {
  throw std::logic_error(std::string("JsonValue accessed as ") + wanted +
                         " but holds another type");
}

std::string shortest_number_text(double v) {
  char buf[32];
  const auto result = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, result.ptr);
}

bool is_scalar(const JsonValue& v) { return !v.is_array() && !v.is_object(); }

}  // namespace

// ----------------------------------------------------------------------------------- JsonValue

JsonValue JsonValue::make_null(SourceLocation where) {
  JsonValue v;
  v.where_ = std::move(where);
  return v;
}

JsonValue JsonValue::make_bool(bool value, SourceLocation where) {
  JsonValue v;
  v.type_ = JsonType::Bool;
  v.bool_ = value;
  v.where_ = std::move(where);
  return v;
}

JsonValue JsonValue::make_number(double value, SourceLocation where, std::string text) {
  JsonValue v;
  v.type_ = JsonType::Number;
  v.number_ = value;
  v.text_ = text.empty() ? shortest_number_text(value) : std::move(text);
  v.where_ = std::move(where);
  return v;
}

JsonValue JsonValue::make_string(std::string value, SourceLocation where) {
  JsonValue v;
  v.type_ = JsonType::String;
  v.text_ = std::move(value);
  v.where_ = std::move(where);
  return v;
}

JsonValue JsonValue::make_array(SourceLocation where) {
  JsonValue v;
  v.type_ = JsonType::Array;
  v.where_ = std::move(where);
  return v;
}

JsonValue JsonValue::make_object(SourceLocation where) {
  JsonValue v;
  v.type_ = JsonType::Object;
  v.where_ = std::move(where);
  return v;
}

JsonValue JsonValue::make_vec3(const Vec3& p, SourceLocation where) {
  JsonValue v = make_array(where);
  for (int i = 0; i < 3; ++i) v.append(make_number(p[i], where));
  return v;
}

bool JsonValue::as_bool() const {
  if (!is_bool()) wrong_type("bool");
  return bool_;
}

double JsonValue::as_number() const {
  if (!is_number()) wrong_type("number");
  return number_;
}

const std::string& JsonValue::number_text() const {
  if (!is_number()) wrong_type("number");
  return text_;
}

const std::string& JsonValue::as_string() const {
  if (!is_string()) wrong_type("string");
  return text_;
}

const std::vector<JsonValue>& JsonValue::items() const {
  if (!is_array()) wrong_type("array");
  return items_;
}

std::vector<JsonValue>& JsonValue::items() {
  if (!is_array()) wrong_type("array");
  return items_;
}

const std::vector<JsonMember>& JsonValue::members() const {
  if (!is_object()) wrong_type("object");
  return members_;
}

std::vector<JsonMember>& JsonValue::members() {
  if (!is_object()) wrong_type("object");
  return members_;
}

size_t JsonValue::size() const {
  return is_array() ? items_.size() : (is_object() ? members_.size() : 0);
}

const JsonMember* JsonValue::find_member(std::string_view key) const {
  if (!is_object()) return nullptr;
  for (const JsonMember& m : members_)
    if (m.key == key) return &m;
  return nullptr;
}

const JsonValue* JsonValue::find(std::string_view key) const {
  const JsonMember* m = find_member(key);
  return m ? &m->value : nullptr;
}

JsonValue* JsonValue::find(std::string_view key) {
  return const_cast<JsonValue*>(static_cast<const JsonValue*>(this)->find(key));
}

void JsonValue::append(JsonValue value) { items().push_back(std::move(value)); }

JsonValue& JsonValue::set(std::string key, JsonValue value, SourceLocation key_where) {
  for (JsonMember& m : members())
    if (m.key == key) return m.value = std::move(value);
  members_.push_back({std::move(key), std::move(key_where), std::move(value)});
  return members_.back().value;
}

JsonValue make_json(double value) {
  return std::isfinite(value) ? JsonValue::make_number(value) : JsonValue::make_null();
}

JsonValue make_json(bool value) { return JsonValue::make_bool(value); }

JsonValue make_json(std::string value) { return JsonValue::make_string(std::move(value)); }

JsonValue make_json_object(std::initializer_list<std::pair<std::string_view, JsonValue>> members) {
  JsonValue object = JsonValue::make_object();
  for (const auto& [key, value] : members) object.set(std::string(key), value);
  return object;
}

std::string json_quote(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\b':
        out += "\\b";
        break;
      case '\f':
        out += "\\f";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

void JsonValue::dump_to(std::string& out, int indent, int level) const {
  auto newline = [&](int lvl) {
    out += '\n';
    out.append(static_cast<size_t>(indent * lvl), ' ');
  };
  switch (type_) {
    case JsonType::Null:
      out += "null";
      return;
    case JsonType::Bool:
      out += bool_ ? "true" : "false";
      return;
    case JsonType::Number:
      out += text_;
      return;
    case JsonType::String:
      out += json_quote(text_);
      return;
    case JsonType::Array: {
      // Arrays of scalars (vectors, colours) stay on one line: they read as one value.
      bool flat = indent < 0;
      if (!flat) {
        flat = true;
        for (const JsonValue& v : items_) flat = flat && is_scalar(v);
      }
      out += '[';
      for (size_t i = 0; i < items_.size(); ++i) {
        if (i) out += flat ? ", " : ",";
        if (!flat) newline(level + 1);
        items_[i].dump_to(out, indent, level + 1);
      }
      if (!flat && !items_.empty()) newline(level);
      out += ']';
      return;
    }
    case JsonType::Object: {
      const bool flat = indent < 0;
      out += '{';
      for (size_t i = 0; i < members_.size(); ++i) {
        if (i) out += flat ? ", " : ",";
        if (!flat) newline(level + 1);
        out += json_quote(members_[i].key);
        out += ": ";
        members_[i].value.dump_to(out, indent, level + 1);
      }
      if (!flat && !members_.empty()) newline(level);
      out += '}';
      return;
    }
  }
}

std::string JsonValue::dump(int indent) const {
  std::string out;
  dump_to(out, indent, 0);
  return out;
}

std::string JsonValue::describe() const {
  constexpr size_t kMaxQuoted = 48;
  auto shorten = [&](std::string s) {
    if (s.size() > kMaxQuoted) s = s.substr(0, kMaxQuoted - 3) + "...";
    return s;
  };
  switch (type_) {
    case JsonType::Null:
      return "null";
    case JsonType::Bool:
      return bool_ ? "true" : "false";
    case JsonType::Number:
      return "number " + text_;
    case JsonType::String:
      return "string " + shorten(json_quote(text_));
    case JsonType::Array:
      return "array " + shorten(dump());
    case JsonType::Object:
      return "object " + shorten(dump());
  }
  return {};
}

}  // namespace lmm
