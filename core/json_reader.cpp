// Typed access to located JSON values, typo suggestions, and -D overrides.

#include <algorithm>
#include <array>
#include <charconv>
#include <climits>
#include <cmath>

#include "core/json.h"

namespace lmm {

namespace {

std::string quote_name(std::string_view name) { return std::string("'").append(name).append("'"); }

[[noreturn]] void expected(const JsonValue& value, std::string_view what, std::string_view name) {
  throw SceneError(value.where(), "expected " + std::string(what) + " for " + quote_name(name) +
                                      ", found " + value.describe());
}

// Optimal string alignment distance: Levenshtein plus adjacent transpositions, the usual typos.
size_t edit_distance(std::string_view a, std::string_view b) {
  const size_t n = a.size(), m = b.size();
  std::vector<std::vector<size_t>> d(n + 1, std::vector<size_t>(m + 1));
  for (size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (size_t i = 1; i <= n; ++i) {
    for (size_t j = 1; j <= m; ++j) {
      const size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[n][m];
}

template <typename Candidates>
std::string closest(std::string_view word, const Candidates& candidates) {
  // A third of the word's length, at least one edit, at most three: "radious" -> "radius",
  // "color" -> "colour", but "x" is not a typo of "kd".
  const size_t limit = std::clamp<size_t>(word.size() / 3, 1, 3);
  std::string best;
  size_t best_distance = limit + 1;
  for (const auto& candidate : candidates) {
    const size_t d = edit_distance(word, candidate);
    if (d < best_distance) {
      best_distance = d;
      best = std::string(candidate);
    }
  }
  return best;
}

}  // namespace

std::string closest_match(std::string_view word, std::span<const std::string_view> candidates) {
  return closest(word, candidates);
}

std::string closest_match(std::string_view word, std::span<const std::string> candidates) {
  return closest(word, candidates);
}

double json_number(const JsonValue& value, std::string_view name) {
  if (!value.is_number()) expected(value, "a number", name);
  return value.as_number();
}

int json_int(const JsonValue& value, std::string_view name) {
  if (!value.is_number()) expected(value, "an integer", name);
  const double v = value.as_number();
  if (v != std::floor(v)) expected(value, "an integer", name);
  if (v < INT_MIN || v > INT_MAX)
    throw SceneError(value.where(), quote_name(name) + " is out of the integer range, found " +
                                        value.number_text());
  return static_cast<int>(v);
}

bool json_bool(const JsonValue& value, std::string_view name) {
  if (!value.is_bool()) expected(value, "true or false", name);
  return value.as_bool();
}

const std::string& json_string(const JsonValue& value, std::string_view name) {
  if (!value.is_string()) expected(value, "a string", name);
  return value.as_string();
}

const JsonValue& json_array(const JsonValue& value, std::string_view name) {
  if (!value.is_array()) expected(value, "an array", name);
  return value;
}

namespace {

std::array<double, 3> json_triple(const JsonValue& value, std::string_view name, const char* what) {
  if (!value.is_array() || value.size() != 3) expected(value, what, name);
  std::array<double, 3> out{};
  for (size_t i = 0; i < 3; ++i)
    out[i] = json_number(value.items()[i], std::string(name) + "[" + std::to_string(i) + "]");
  return out;
}

}  // namespace

Vec3 json_vec3(const JsonValue& value, std::string_view name) {
  const auto t = json_triple(value, name, "an array of 3 numbers [x, y, z]");
  return {t[0], t[1], t[2]};
}

Rgb json_rgb(const JsonValue& value, std::string_view name) {
  const auto t = json_triple(value, name, "an array of 3 numbers [r, g, b]");
  return {t[0], t[1], t[2]};
}

// --------------------------------------------------------------------------- JsonObjectReader

JsonObjectReader::JsonObjectReader(const JsonValue& object, std::string context,
                                   std::initializer_list<std::string_view> known_keys)
    : object_(object), context_(std::move(context)) {
  if (!object.is_object())
    throw SceneError(object.where(),
                     "expected an object for " + context_ + ", found " + object.describe());
  for (const JsonMember& member : object.members()) {
    if (member.key == "comment") {
      json_string(member.value, "comment");
      continue;
    }
    if (std::find(known_keys.begin(), known_keys.end(), member.key) != known_keys.end()) continue;
    std::string message = "unknown key " + quote_name(member.key) + " in " + context_;
    const std::string suggestion = closest_match(
        member.key, std::span<const std::string_view>(known_keys.begin(), known_keys.size()));
    if (!suggestion.empty()) {
      message += " (did you mean " + quote_name(suggestion) + "?)";
    } else {
      message += " (known keys:";
      for (std::string_view k : known_keys) message.append(" ").append(k);
      message += ")";
    }
    throw SceneError(member.key_where, message);
  }
}

const JsonValue& JsonObjectReader::require(std::string_view key) const {
  if (const JsonValue* v = object_.find(key)) return *v;
  throw SceneError(object_.where(), "missing key " + quote_name(key) + " in " + context_);
}

// ------------------------------------------------------------------------------------ Overrides

namespace {

bool parse_index(std::string_view part, size_t& index) {
  if (part.empty() ||
      !std::all_of(part.begin(), part.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return false;
  const auto r = std::from_chars(part.data(), part.data() + part.size(), index);
  return r.ec == std::errc();
}

const char* type_name(const JsonValue& v) {
  switch (v.type()) {
    case JsonType::Null:
      return "null";
    case JsonType::Bool:
      return "a boolean";
    case JsonType::Number:
      return "a number";
    case JsonType::String:
      return "a string";
    case JsonType::Array:
      return "an array";
    case JsonType::Object:
      return "an object";
  }
  return "";
}

}  // namespace

void apply_json_override(JsonValue& root, std::string_view assignment) {
  const size_t eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw UsageError("-D expects path=value (e.g. -D camera.fov=30), found '" +
                     std::string(assignment) + "'");
  // "path+=value" appends value to the array at path (an absent key becomes a new array).
  const bool append = assignment[eq - 1] == '+';
  const std::string_view path = assignment.substr(0, append ? eq - 1 : eq);
  const std::string_view value_text = assignment.substr(eq + 1);
  if (path.empty())
    throw UsageError("-D expects path+=value (e.g. -D 'shapes+={...}'), found '" +
                     std::string(assignment) + "'");

  std::string shown(assignment);
  if (shown.size() > 60) shown = shown.substr(0, 57) + "...";
  const std::string label = "<-D " + shown + ">";

  // Split the path, remembering the column of each part for messages.
  struct Part {
    std::string_view name;
    SourceLocation where;
  };
  std::vector<Part> parts;
  for (size_t start = 0;;) {
    const size_t dot = path.find('.', start);
    const std::string_view name =
        path.substr(start, dot == std::string_view::npos ? dot : dot - start);
    if (name.empty()) throw UsageError("-D path '" + std::string(path) + "' has an empty part");
    parts.push_back({name, {label, 1, static_cast<int>(start) + 1}});
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }

  const int value_column = static_cast<int>(eq) + 2;
  JsonValue value;
  try {
    value = parse_json(value_text, label, value_column);
  } catch (const SceneError&) {
    // Text that is not JSON is meant as a string: -D name=my_scene.
    value = JsonValue::make_string(std::string(value_text), {label, 1, value_column});
  }

  JsonValue* node = &root;
  std::string walked;  // the path so far, for messages
  for (size_t i = 0; i < parts.size(); ++i) {
    const Part& part = parts[i];
    const bool last = i + 1 == parts.size();
    const std::string container = walked.empty() ? "the scene" : quote_name(walked);
    // The array that path+=value appends to (node's member or element `part`), or nullptr.
    const auto append_to = [&](JsonValue* target) {
      if (!target->is_array())
        throw SceneError(part.where, "cannot append to '" + std::string(path) + "': it is " +
                                         type_name(*target) + ", not an array");
      target->append(std::move(value));
    };
    if (node->is_object()) {
      JsonValue* child = node->find(part.name);
      if (last && append) {
        if (child) {
          append_to(child);
        } else {
          JsonValue array = JsonValue::make_array(part.where);
          array.append(std::move(value));
          node->set(std::string(part.name), std::move(array), part.where);
        }
        return;
      }
      if (last) {
        node->set(std::string(part.name), std::move(value), part.where);
        return;
      }
      if (!child)
        child = &node->set(std::string(part.name), JsonValue::make_object(part.where), part.where);
      node = child;
    } else if (node->is_array()) {
      size_t index = 0;
      if (!parse_index(part.name, index))
        throw SceneError(part.where, container +
                                         " is an array: expected an element index, found '" +
                                         std::string(part.name) + "'");
      if (index >= node->size())
        throw SceneError(part.where, "index " + std::to_string(index) + " is out of range: " +
                                         container + " has " + std::to_string(node->size()) +
                                         (node->size() == 1 ? " element" : " elements"));
      if (last && append) {
        append_to(&node->items()[index]);
        return;
      }
      if (last) {
        node->items()[index] = std::move(value);
        return;
      }
      node = &node->items()[index];
    } else {
      throw SceneError(part.where, "cannot set '" + std::string(path) + "': " + container + " is " +
                                       type_name(*node) + ", not an object or array");
    }
    if (!walked.empty()) walked += '.';
    walked += part.name;
  }
}

}  // namespace lmm
