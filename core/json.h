#pragma once
// JSON with source locations. nlohmann::json cannot say where a value came from, and every scene
// error must name file:line:col, so scene files are read by this small parser instead. Objects keep
// the file's key order; duplicate keys, NaN/Infinity and numbers that overflow are errors.
// JsonValue::dump is also what every JSON file the project writes goes through (statistics,
// bench results, generated scenes), so they share one number format and keep insertion order.
//
// Columns are 1-based and count UTF-8 code points, so they match what an editor shows.

#include <concepts>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/colour.h"
#include "core/error.h"
#include "core/math.h"

namespace lmm {

enum class JsonType { Null, Bool, Number, String, Array, Object };

struct JsonMember;

class JsonValue {
 public:
  JsonValue() = default;  // null with no location

  static JsonValue make_null(SourceLocation where = {});
  static JsonValue make_bool(bool value, SourceLocation where = {});
  // `text` is how the number is quoted in messages; empty means the shortest round-trip form.
  static JsonValue make_number(double value, SourceLocation where = {}, std::string text = {});
  static JsonValue make_string(std::string value, SourceLocation where = {});
  static JsonValue make_array(SourceLocation where = {});
  static JsonValue make_object(SourceLocation where = {});
  static JsonValue make_vec3(const Vec3& v, SourceLocation where = {});

  JsonType type() const { return type_; }
  bool is_null() const { return type_ == JsonType::Null; }
  bool is_bool() const { return type_ == JsonType::Bool; }
  bool is_number() const { return type_ == JsonType::Number; }
  bool is_string() const { return type_ == JsonType::String; }
  bool is_array() const { return type_ == JsonType::Array; }
  bool is_object() const { return type_ == JsonType::Object; }
  // Where the value starts (its first character) in the source.
  const SourceLocation& where() const { return where_; }

  // Accessors of the payload; calling the wrong one is a programming error (std::logic_error).
  bool as_bool() const;
  double as_number() const;
  const std::string& number_text() const;  // the number as written in the source
  const std::string& as_string() const;
  const std::vector<JsonValue>& items() const;
  std::vector<JsonValue>& items();
  const std::vector<JsonMember>& members() const;
  std::vector<JsonMember>& members();
  size_t size() const;  // elements of an array or members of an object, else 0

  // Object lookup; nullptr when absent or when this is not an object.
  const JsonValue* find(std::string_view key) const;
  JsonValue* find(std::string_view key);
  const JsonMember* find_member(std::string_view key) const;

  void append(JsonValue value);  // arrays only
  // Objects only: replaces the value of an existing key in place (keeping its position and key
  // location) or appends a new member. Returns the stored value.
  JsonValue& set(std::string key, JsonValue value, SourceLocation key_where = {});

  // How error messages quote the value: `string "abc"`, `number 1.5`, `true`, `array [1, 2]`.
  // Long values are shortened with "...".
  std::string describe() const;
  // JSON text. indent < 0: one line; otherwise members and non-scalar elements one per line.
  std::string dump(int indent = -1) const;

 private:
  void dump_to(std::string& out, int indent, int level) const;

  JsonType type_ = JsonType::Null;
  bool bool_ = false;
  double number_ = 0.0;
  std::string text_;  // string payload, or the source text of a number
  std::vector<JsonValue> items_;
  std::vector<JsonMember> members_;
  SourceLocation where_;
};

struct JsonMember {
  std::string key;
  SourceLocation key_where;
  JsonValue value;
};

// Parses one JSON document. Errors throw SceneError at the offending character, e.g.
// "spheres.json:12:7: error: expected ',' or '}' after object member, found 'x'".
// first_column offsets the columns of line 1 (used for -D values quoted inside a longer text).
JsonValue parse_json(std::string_view text, const std::string& file_name, int first_column = 1);

// Quotes text for messages as JSON does: "abc" with escapes.
std::string json_quote(std::string_view text);

// Values to write, without a source location. A number that is not finite becomes null (JSON has
// no NaN or infinity); an integer keeps all its digits, beyond the 2^53 a double holds exactly.
JsonValue make_json(double value);
JsonValue make_json(bool value);
JsonValue make_json(std::string value);
inline JsonValue make_json(const char* value) { return make_json(std::string(value)); }
template <std::integral T>
requires(!std::same_as<T, bool>) JsonValue make_json(T value) {
  return JsonValue::make_number(static_cast<double>(value), {}, std::to_string(value));
}
// An object of these members in this order: make_json_object({{"rays", make_json(n)}, ...}).
JsonValue make_json_object(std::initializer_list<std::pair<std::string_view, JsonValue>> members);

// --- Typed access for interpreters. `name` is the key or element being read ("radius",
// "centre[1]"); failures throw SceneError at the value, quoting it:
// "expected a number for 'radius', found string \"abc\"".

double json_number(const JsonValue& value, std::string_view name);
int json_int(const JsonValue& value, std::string_view name);  // an integral number in int range
bool json_bool(const JsonValue& value, std::string_view name);
const std::string& json_string(const JsonValue& value, std::string_view name);
Vec3 json_vec3(const JsonValue& value, std::string_view name);  // [x, y, z]
Rgb json_rgb(const JsonValue& value, std::string_view name);    // [r, g, b]
const JsonValue& json_array(const JsonValue& value, std::string_view name);

// The candidate closest to `word` by edit distance when it is close enough to be a likely typo,
// else empty.
std::string closest_match(std::string_view word, std::span<const std::string_view> candidates);
std::string closest_match(std::string_view word, std::span<const std::string> candidates);

// Reads the members of one JSON object. The constructor rejects a non-object and any key not in
// `known_keys` ("comment", a free-form string for people reading the file, is always allowed):
//   unknown key 'radious' in sphere (did you mean 'radius'?)
class JsonObjectReader {
 public:
  // `context` names the object in messages: "camera", "sphere", "material 'glass'".
  JsonObjectReader(const JsonValue& object, std::string context,
                   std::initializer_list<std::string_view> known_keys);

  const JsonValue& object() const { return object_; }
  const std::string& context() const { return context_; }
  const JsonValue* find(std::string_view key) const { return object_.find(key); }
  // "missing key 'radius' in sphere", at the object.
  const JsonValue& require(std::string_view key) const;

 private:
  const JsonValue& object_;
  std::string context_;
};

// Applies one "dotted.path=value" assignment (the text of a -D option) to a parsed tree, before
// it is interpreted. The value is JSON, or a string when it does not parse as JSON. Path parts
// index arrays when the container is an array; missing object keys are created (with objects for
// the intermediate parts). Values and errors carry the location "<-D path=value>:1:col", columns
// counting within "path=value". "path+=value" appends the value to the array at path (a missing
// object key becomes a one-element array), e.g. -D 'shapes+={"type":"sphere",...}'. A malformed
// assignment throws UsageError; a path that cannot be followed (index out of range, a scalar in
// the way, an append to a non-array) throws SceneError.
void apply_json_override(JsonValue& root, std::string_view assignment);

}  // namespace lmm
