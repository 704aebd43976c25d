#include "core/json.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

namespace lmm {
namespace {

// Parses text that must fail and checks the message and where it points.
void expect_parse_error(const std::string& text, const std::string& message, int line, int column) {
  try {
    parse_json(text, "t.json");
    ADD_FAILURE() << "no error for: " << text;
  } catch (const SceneError& e) {
    EXPECT_EQ(e.message(), message) << "for: " << text;
    EXPECT_EQ(e.where().file, "t.json");
    EXPECT_EQ(e.where().line, line) << "for: " << text << "\n" << e.what();
    EXPECT_EQ(e.where().column, column) << "for: " << text << "\n" << e.what();
  }
}

TEST(Json, ParsesEveryKindOfValue) {
  const JsonValue v = parse_json(
      R"({"n": null, "t": true, "f": false, "i": -12, "x": 1.5e2, "s": "a\"b\\c\n\u00e9\ud83d\ude00",
          "a": [1, [2], {}], "o": {"k": "v"}})",
      "t.json");
  ASSERT_TRUE(v.is_object());
  EXPECT_TRUE(v.find("n")->is_null());
  EXPECT_TRUE(v.find("t")->as_bool());
  EXPECT_FALSE(v.find("f")->as_bool());
  EXPECT_EQ(v.find("i")->as_number(), -12.0);
  EXPECT_EQ(v.find("x")->as_number(), 150.0);
  EXPECT_EQ(v.find("x")->number_text(), "1.5e2");
  EXPECT_EQ(v.find("s")->as_string(), "a\"b\\c\n\xC3\xA9\xF0\x9F\x98\x80");
  const JsonValue& a = *v.find("a");
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a.items()[1].items()[0].as_number(), 2.0);
  EXPECT_TRUE(a.items()[2].is_object());
  EXPECT_EQ(v.find("o")->find("k")->as_string(), "v");
  EXPECT_EQ(v.find("missing"), nullptr);
}

TEST(Json, KeepsTheFileOrderOfKeys) {
  const JsonValue v = parse_json(R"({"zeta": 1, "alpha": 2, "mid": 3})", "t.json");
  ASSERT_EQ(v.members().size(), 3u);
  EXPECT_EQ(v.members()[0].key, "zeta");
  EXPECT_EQ(v.members()[1].key, "alpha");
  EXPECT_EQ(v.members()[2].key, "mid");
}

TEST(Json, LocationsAreExactLineAndColumn) {
  const std::string text = "{\n  \"camera\": {\"fov\": 40},\n\t\"list\": [1,\n    \"two\"]\n}";
  const JsonValue v = parse_json(text, "scene.json");
  EXPECT_EQ(v.where().to_string(), "scene.json:1:1");
  const JsonMember& camera = v.members()[0];
  EXPECT_EQ(camera.key_where.line, 2);
  EXPECT_EQ(camera.key_where.column, 3);
  EXPECT_EQ(camera.value.where().column, 13);
  const JsonMember& fov = camera.value.members()[0];
  EXPECT_EQ(fov.key_where.column, 14);
  EXPECT_EQ(fov.value.where().line, 2);
  EXPECT_EQ(fov.value.where().column, 21);
  const JsonValue& list = *v.find("list");
  EXPECT_EQ(list.where().line, 3);
  EXPECT_EQ(list.where().column, 10);  // a tab is one column
  EXPECT_EQ(list.items()[1].where().line, 4);
  EXPECT_EQ(list.items()[1].where().column, 5);
}

TEST(Json, ColumnsCountCharactersNotBytes) {
  // "é" is two bytes in UTF-8 but one column in an editor.
  const JsonValue v = parse_json("{\"\xC3\xA9\": 1, \"b\": 2}", "t.json");
  EXPECT_EQ(v.find("b")->where().column, 15);
}

TEST(Json, CrLfLineEndingsCountOneLine) {
  const JsonValue v = parse_json("{\r\n\"a\": 1,\r\n\"b\": 2\r\n}", "t.json");
  EXPECT_EQ(v.find("b")->where().line, 3);
  EXPECT_EQ(v.find("b")->where().column, 6);
}

TEST(Json, SyntaxErrorsNameTheProblemAndItsPlace) {
  expect_parse_error("{\n  \"a\": 1\n  x}", "expected ',' or '}' after object member, found 'x'", 3,
                     3);
  expect_parse_error("[1 2]", "expected ',' or ']' after array element, found '2'", 1, 4);
  expect_parse_error("{\"a\" 1}", "expected ':' after object key 'a', found '1'", 1, 6);
  expect_parse_error("{a: 1}", "expected a string key or '}', found 'a'", 1, 2);
  expect_parse_error("{\"a\": 1,}", "trailing ',' before '}' (not allowed in JSON)", 1, 8);
  expect_parse_error("[1,]", "trailing ',' before ']' (not allowed in JSON)", 1, 3);
  expect_parse_error("{\"a\": }", "expected a value for key 'a', found '}'", 1, 7);
  expect_parse_error("", "expected a JSON value, found end of input", 1, 1);
  expect_parse_error("{} x", "expected end of input after the JSON value, found 'x'", 1, 4);
  expect_parse_error("[tru]", "expected a JSON value, found 'tru'", 1, 2);
  expect_parse_error("['a']",
                     "expected a JSON value, found a single quote (JSON strings use double quotes)",
                     1, 2);
  expect_parse_error("{\"a\": 1, // note\n}",
                     "comments are not allowed in JSON (use a \"comment\" key)", 1, 10);
}

TEST(Json, UnterminatedContainersSayWhereTheyStart) {
  expect_parse_error("{\n\"a\": [1,\n2",
                     "expected ',' or ']' after array element, found end of input "
                     "(the array starts at 2:6)",
                     3, 2);
  expect_parse_error("{\"a\": 1",
                     "expected ',' or '}' after object member, found end of input "
                     "(the object starts at 1:1)",
                     1, 8);
}

TEST(Json, StringErrors) {
  expect_parse_error("[\"abc", "unterminated string (no closing '\"')", 1, 2);
  expect_parse_error("[\"ab\ncd\"]", "unterminated string (a newline before the closing '\"')", 1,
                     2);
  expect_parse_error("[\"a\\qb\"]", "invalid escape '\\q' in string", 1, 4);
  expect_parse_error("[\"\\u12G4\"]", "expected 4 hex digits after '\\u', found 'G4'", 1, 3);
  expect_parse_error("[\"\\udc00\"]", "unpaired UTF-16 surrogate in '\\u' escape", 1, 3);
  expect_parse_error("[\"a\tb\"]",
                     "control characters must be escaped in JSON strings, found a tab", 1, 4);
}

TEST(Json, NumberErrors) {
  expect_parse_error("[1e999]", "number 1e999 is out of range (it overflows to infinity)", 1, 2);
  expect_parse_error("[-1.5e400]", "number -1.5e400 is out of range (it overflows to infinity)", 1,
                     2);
  expect_parse_error("[012]", "leading zeros are not allowed in JSON numbers", 1, 2);
  expect_parse_error("[1.]", "expected a digit after '.', found ']'", 1, 4);
  expect_parse_error("[1e+]", "expected a digit in the exponent, found ']'", 1, 5);
  expect_parse_error("[-x]", "expected a digit after '-', found 'x'", 1, 3);
  expect_parse_error("[+1]", "JSON numbers cannot start with '+'", 1, 2);
  expect_parse_error("[.5]", "JSON numbers need a digit before '.'", 1, 2);
  expect_parse_error("[NaN]", "JSON has no NaN or Infinity, found 'NaN'", 1, 2);
  expect_parse_error("[-Infinity]", "JSON has no NaN or Infinity", 1, 2);
}

TEST(Json, UnderflowIsZeroNotAnError) {
  const JsonValue v = parse_json("[1e-400, 0.00001e-320]", "t.json");
  EXPECT_EQ(v.items()[0].as_number(), 0.0);
  EXPECT_EQ(v.items()[1].as_number(), 0.0);
}

TEST(Json, DuplicateKeysAreErrors) {
  expect_parse_error("{\n  \"radius\": 1,\n  \"radius\": 2\n}",
                     "duplicate key 'radius' (first defined at 2:3)", 3, 3);
}

TEST(Json, DeepNestingIsAnErrorNotACrash) {
  const std::string text(100000, '[');
  EXPECT_THROW(parse_json(text, "t.json"), SceneError);
}

TEST(Json, ErrorTextReadsLikeACompiler) {
  try {
    parse_json("{\n  \"a\": 1\n  x}", "spheres.json");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_STREQ(e.what(),
                 "spheres.json:3:3: error: expected ',' or '}' after object member, found 'x'");
  }
}

TEST(Json, DumpAndDescribe) {
  const JsonValue v = parse_json(R"({"a": [1, 2.50, "x"], "b": {"c": null, "d": true}})", "t.json");
  EXPECT_EQ(v.dump(), R"({"a": [1, 2.50, "x"], "b": {"c": null, "d": true}})");
  EXPECT_EQ(v.dump(2),
            "{\n  \"a\": [1, 2.50, \"x\"],\n  \"b\": {\n    \"c\": null,\n    \"d\": true\n  }\n}");
  EXPECT_EQ(v.find("a")->describe(), "array [1, 2.50, \"x\"]");
  EXPECT_EQ(v.find("a")->items()[2].describe(), "string \"x\"");
  EXPECT_EQ(v.find("a")->items()[1].describe(), "number 2.50");
  EXPECT_EQ(parse_json(v.dump(2), "again").dump(), v.dump());
  EXPECT_EQ(json_quote("a\"b\n\x01"), "\"a\\\"b\\n\\u0001\"");
}

// What the project's JSON files are written from: integers keep every digit, numbers round-trip
// in their shortest form, and NaN or infinity (not JSON) become null.
TEST(Json, MadeValuesDumpExactly) {
  const JsonValue v =
      make_json_object({{"big", make_json(std::uint64_t{18446744073709551615ull})},
                        {"negative", make_json(-42)},
                        {"tenth", make_json(0.1)},
                        {"infinite", make_json(std::numeric_limits<double>::infinity())},
                        {"nan", make_json(std::nan(""))},
                        {"yes", make_json(true)},
                        {"inner", make_json_object({{"name", make_json("a\"b")}})}});
  EXPECT_EQ(v.dump(), R"({"big": 18446744073709551615, "negative": -42, "tenth": 0.1, )"
                      R"("infinite": null, "nan": null, "yes": true, "inner": {"name": "a\"b"}})");
}

TEST(JsonAccess, TypedGettersQuoteTheOffendingValue) {
  const JsonValue v =
      parse_json(R"({"radius": "abc", "spp": 1.5, "centre": [1, "y", 3], "v": [1, 2]})", "s.json");
  try {
    json_number(*v.find("radius"), "radius");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.message(), "expected a number for 'radius', found string \"abc\"");
    EXPECT_EQ(e.where().to_string(), "s.json:1:12");
  }
  try {
    json_int(*v.find("spp"), "spp");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.message(), "expected an integer for 'spp', found number 1.5");
  }
  try {
    json_vec3(*v.find("centre"), "centre");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.message(), "expected a number for 'centre[1]', found string \"y\"");
    EXPECT_EQ(e.where().column, 45);
  }
  try {
    json_vec3(*v.find("v"), "v");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.message(), "expected an array of 3 numbers [x, y, z] for 'v', found array [1, 2]");
  }
  EXPECT_EQ(json_int(parse_json("3.0", "t"), "n"), 3);
  EXPECT_THROW(json_int(parse_json("1e20", "t"), "n"), SceneError);
}

TEST(JsonAccess, ObjectReaderRejectsUnknownKeysWithASuggestion) {
  const JsonValue v = parse_json("{\"centre\": [0,0,0],\n \"radious\": 1}", "s.json");
  try {
    JsonObjectReader reader(v, "sphere", {"type", "centre", "radius"});
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.message(), "unknown key 'radious' in sphere (did you mean 'radius'?)");
    EXPECT_EQ(e.where().line, 2);
    EXPECT_EQ(e.where().column, 2);
  }
  const JsonValue far = parse_json(R"({"zzzzzz": 1})", "s.json");
  try {
    JsonObjectReader reader(far, "light", {"position", "intensity"});
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.message(), "unknown key 'zzzzzz' in light (known keys: position intensity)");
  }
  const JsonValue with_comment = parse_json(R"({"comment": "why", "radius": 1})", "s.json");
  const JsonObjectReader reader(with_comment, "sphere", {"radius"});
  EXPECT_EQ(reader.find("radius")->as_number(), 1.0);
  try {
    reader.require("centre");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.message(), "missing key 'centre' in sphere");
    EXPECT_EQ(e.where().column, 1);
  }
}

TEST(JsonAccess, ClosestMatch) {
  const std::string_view keys[] = {"colour", "kd", "ks", "exponent"};
  EXPECT_EQ(closest_match("color", keys), "colour");
  EXPECT_EQ(closest_match("exponnet", keys), "exponent");
  EXPECT_EQ(closest_match("kx", keys), "kd");
  EXPECT_EQ(closest_match("banana", keys), "");
}

TEST(JsonOverride, SetsNestedValuesAndCreatesMissingKeys) {
  JsonValue v = parse_json(
      R"({"camera": {"fov": 40}, "lights": [{"intensity": 1}, {"intensity": 2}]})", "t.json");
  apply_json_override(v, "camera.fov=30");
  apply_json_override(v, "lights.1.intensity=[50,50,50]");
  apply_json_override(v, "render.spp=4");
  apply_json_override(v, "name=my scene");
  EXPECT_EQ(v.find("camera")->find("fov")->as_number(), 30.0);
  const JsonValue& intensity = *v.find("lights")->items()[1].find("intensity");
  ASSERT_TRUE(intensity.is_array());
  EXPECT_EQ(intensity.items()[2].as_number(), 50.0);
  EXPECT_EQ(v.find("render")->find("spp")->as_number(), 4.0);
  EXPECT_EQ(v.find("name")->as_string(), "my scene");
  // The value's location names the override; columns count within "path=value".
  EXPECT_EQ(intensity.where().file, "<-D lights.1.intensity=[50,50,50]>");
  EXPECT_EQ(intensity.where().column, 20);
  EXPECT_EQ(intensity.items()[1].where().column, 24);
  // Replacing keeps the key where it was in the file.
  EXPECT_EQ(v.find("camera")->members()[0].key, "fov");
  EXPECT_EQ(v.members().back().key, "name");
}

TEST(JsonOverride, ErrorsNameTheOverride) {
  JsonValue v = parse_json(R"({"camera": {"fov": 40}, "lights": [{"intensity": 1}]})", "t.json");
  try {
    apply_json_override(v, "lights.5.intensity=3");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.message(), "index 5 is out of range: 'lights' has 1 element");
    EXPECT_EQ(e.where().to_string(), "<-D lights.5.intensity=3>:1:8");
  }
  try {
    apply_json_override(v, "camera.fov.x=3");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.message(),
              "cannot set 'camera.fov.x': 'camera.fov' is a number, not an object or array");
    EXPECT_EQ(e.where().column, 12);
  }
  try {
    apply_json_override(v, "lights.first=3");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.message(), "'lights' is an array: expected an element index, found 'first'");
  }
  EXPECT_THROW(apply_json_override(v, "camera.fov"), UsageError);
  EXPECT_THROW(apply_json_override(v, "=3"), UsageError);
  EXPECT_THROW(apply_json_override(v, "camera..fov=3"), UsageError);
}

// path+=value appends to an array (a light or a shape added from the command line), creates a
// one-element array for a missing key, and refuses anything that is not an array.
TEST(JsonOverride, AppendsToArrays) {
  JsonValue v = parse_json(
      R"({"shapes": [{"type": "sphere"}], "camera": {"fov": 40}, "lists": [[1]]})", "t.json");
  apply_json_override(v, R"(shapes+={"type": "quad", "material": "floor"})");
  apply_json_override(v, "lights+={\"position\": [0, 5, 0]}");
  apply_json_override(v, "lists.0+=2");
  const JsonValue& shapes = *v.find("shapes");
  ASSERT_EQ(shapes.size(), 2u);
  EXPECT_EQ(shapes.items()[0].find("type")->as_string(), "sphere");
  EXPECT_EQ(shapes.items()[1].find("type")->as_string(), "quad");
  EXPECT_EQ(shapes.items()[1].where().file,
            R"(<-D shapes+={"type": "quad", "material": "floor"}>)");
  ASSERT_TRUE(v.find("lights")->is_array());
  EXPECT_EQ(v.find("lights")->size(), 1u);
  EXPECT_EQ(v.find("lists")->items()[0].items()[1].as_number(), 2.0);
  try {
    apply_json_override(v, "camera.fov+=3");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.message(), "cannot append to 'camera.fov': it is a number, not an array");
  }
  EXPECT_THROW(apply_json_override(v, "camera+=3"), SceneError);
  EXPECT_THROW(apply_json_override(v, "+=3"), UsageError);
}

}  // namespace
}  // namespace lmm
