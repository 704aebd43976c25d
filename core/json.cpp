// A recursive-descent JSON parser that records where every value and key starts.

#include "core/json.h"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace lmm {

namespace {

constexpr int kMaxDepth = 256;

bool is_word_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

bool is_digit(char c) { return c >= '0' && c <= '9'; }

class Parser {
 public:
  Parser(std::string_view text, const std::string& file, int first_column)
      : text_(text), file_(file), col_(first_column) {}

  JsonValue parse_document() {
    // A UTF-8 byte order mark is harmless and some editors write one.
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;
    skip_whitespace();
    if (at_end()) fail(here(), "expected a JSON value, found end of input");
    JsonValue root = parse_value();
    skip_whitespace();
    if (!at_end()) fail(here(), "expected end of input after the JSON value, found " + found());
    return root;
  }

 private:
  bool at_end() const { return pos_ >= text_.size(); }
  char peek() const { return at_end() ? '\0' : text_[pos_]; }
  SourceLocation here() const { return {file_, line_, col_}; }

  void advance() {
    const char c = text_[pos_++];
    if (c == '\n') {
      ++line_;
      col_ = 1;
    } else if ((static_cast<unsigned char>(c) & 0xC0) != 0x80) {
      ++col_;  // continuation bytes of a UTF-8 sequence do not start a new column
    }
  }

  [[noreturn]] void fail(const SourceLocation& where, const std::string& message) const {
    throw SceneError(where, message);
  }

  static std::string position_of(const SourceLocation& where) {
    return std::to_string(where.line) + ":" + std::to_string(where.column);
  }

  // Describes the text at the current position for "found ..." in messages.
  std::string found() const {
    if (at_end()) return "end of input";
    const char c = text_[pos_];
    if (is_word_char(c)) {
      size_t end = pos_;
      while (end < text_.size() && is_word_char(text_[end]) && end - pos_ < 24) ++end;
      return std::string("'").append(text_.substr(pos_, end - pos_)).append("'");
    }
    switch (c) {
      case '\n':
        return "a newline";
      case '\r':
        return "a carriage return";
      case '\t':
        return "a tab";
      case '\'':
        return "a single quote (JSON strings use double quotes)";
      default:
        break;
    }
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7F) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "control character 0x%02X", u);
      return buf;
    }
    size_t len = 1;
    if (u >= 0x80)  // quote the whole UTF-8 sequence
      while (pos_ + len < text_.size() &&
             (static_cast<unsigned char>(text_[pos_ + len]) & 0xC0) == 0x80)
        ++len;
    return "'" + std::string(text_.substr(pos_, len)) + "'";
  }

  void skip_whitespace() {
    while (!at_end()) {
      const char c = text_[pos_];
      if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
        advance();
      } else if (c == '/' && pos_ + 1 < text_.size() &&
                 (text_[pos_ + 1] == '/' || text_[pos_ + 1] == '*')) {
        fail(here(), "comments are not allowed in JSON (use a \"comment\" key)");
      } else {
        return;
      }
    }
  }

  JsonValue parse_value() {
    if (depth_ >= kMaxDepth)
      fail(here(), "JSON nested deeper than " + std::to_string(kMaxDepth) + " levels");
    const char c = peek();
    if (c == '{') return parse_object();
    if (c == '[') return parse_array();
    if (c == '"') {
      const SourceLocation where = here();
      return JsonValue::make_string(parse_string(), where);
    }
    if (c == '-' || is_digit(c)) return parse_number();
    if (is_word_char(c)) return parse_word();
    if (c == '+') fail(here(), "JSON numbers cannot start with '+'");
    if (c == '.') fail(here(), "JSON numbers need a digit before '.'");
    fail(here(), "expected a JSON value, found " + found());
  }

  JsonValue parse_object() {
    const SourceLocation open = here();
    JsonValue object = JsonValue::make_object(open);
    advance();  // '{'
    ++depth_;
    skip_whitespace();
    if (peek() == '}') {
      advance();
      --depth_;
      return object;
    }
    const std::string opened = " (the object starts at " + position_of(open) + ")";
    for (;;) {
      if (peek() != '"') {
        const std::string what = object.size() == 0 ? "expected a string key or '}', found "
                                                    : "expected a string key after ',', found ";
        fail(here(), what + found() + (at_end() ? opened : ""));
      }
      const SourceLocation key_where = here();
      std::string key = parse_string();
      if (const JsonMember* previous = object.find_member(key))
        fail(key_where, "duplicate key '" + key + "' (first defined at " +
                            position_of(previous->key_where) + ")");
      skip_whitespace();
      if (peek() != ':')
        fail(here(), "expected ':' after object key '" + key + "', found " + found());
      advance();
      skip_whitespace();
      if (at_end() || peek() == '}' || peek() == ',')
        fail(here(), "expected a value for key '" + key + "', found " + found());
      JsonValue value = parse_value();
      object.members().push_back({std::move(key), key_where, std::move(value)});
      skip_whitespace();
      if (peek() == '}') {
        advance();
        --depth_;
        return object;
      }
      if (peek() != ',')
        fail(here(), "expected ',' or '}' after object member, found " + found() +
                         (at_end() ? opened : ""));
      const SourceLocation comma = here();
      advance();
      skip_whitespace();
      if (peek() == '}') fail(comma, "trailing ',' before '}' (not allowed in JSON)");
    }
  }

  JsonValue parse_array() {
    const SourceLocation open = here();
    JsonValue array = JsonValue::make_array(open);
    advance();  // '['
    ++depth_;
    skip_whitespace();
    if (peek() == ']') {
      advance();
      --depth_;
      return array;
    }
    const std::string opened = " (the array starts at " + position_of(open) + ")";
    for (;;) {
      if (at_end() || peek() == ',' || peek() == ']')
        fail(here(), "expected an array element, found " + found() + (at_end() ? opened : ""));
      array.append(parse_value());
      skip_whitespace();
      if (peek() == ']') {
        advance();
        --depth_;
        return array;
      }
      if (peek() != ',')
        fail(here(), "expected ',' or ']' after array element, found " + found() +
                         (at_end() ? opened : ""));
      const SourceLocation comma = here();
      advance();
      skip_whitespace();
      if (peek() == ']') fail(comma, "trailing ',' before ']' (not allowed in JSON)");
    }
  }

  static void append_utf8(std::string& out, uint32_t cp) {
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

  // Four hex digits after "\u"; the position is at the first digit.
  uint32_t parse_hex4(const SourceLocation& escape) {
    uint32_t value = 0;
    for (int i = 0; i < 4; ++i) {
      const char c = peek();
      uint32_t digit;
      if (is_digit(c))
        digit = static_cast<uint32_t>(c - '0');
      else if (c >= 'a' && c <= 'f')
        digit = static_cast<uint32_t>(c - 'a' + 10);
      else if (c >= 'A' && c <= 'F')
        digit = static_cast<uint32_t>(c - 'A' + 10);
      else
        fail(escape, "expected 4 hex digits after '\\u', found " + found());
      value = value * 16 + digit;
      advance();
    }
    return value;
  }

  std::string parse_string() {
    const SourceLocation open = here();
    advance();  // '"'
    std::string out;
    for (;;) {
      if (at_end()) fail(open, "unterminated string (no closing '\"')");
      const char c = text_[pos_];
      if (c == '"') {
        advance();
        return out;
      }
      if (c == '\n') fail(open, "unterminated string (a newline before the closing '\"')");
      if (static_cast<unsigned char>(c) < 0x20)
        fail(here(), "control characters must be escaped in JSON strings, found " + found());
      if (c != '\\') {
        out += c;
        advance();
        continue;
      }
      const SourceLocation escape = here();
      advance();
      const char e = peek();
      if (at_end()) fail(open, "unterminated string (no closing '\"')");
      advance();
      switch (e) {
        case '"':
          out += '"';
          break;
        case '\\':
          out += '\\';
          break;
        case '/':
          out += '/';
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
          uint32_t cp = parse_hex4(escape);
          if (cp >= 0xDC00 && cp <= 0xDFFF)
            fail(escape, "unpaired UTF-16 surrogate in '\\u' escape");
          if (cp >= 0xD800 && cp <= 0xDBFF) {
            if (peek() != '\\' || pos_ + 1 >= text_.size() || text_[pos_ + 1] != 'u')
              fail(escape, "unpaired UTF-16 surrogate in '\\u' escape");
            advance();
            advance();
            const uint32_t low = parse_hex4(escape);
            if (low < 0xDC00 || low > 0xDFFF)
              fail(escape, "unpaired UTF-16 surrogate in '\\u' escape");
            cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
          }
          append_utf8(out, cp);
          break;
        }
        default: {
          std::string shown(1, e);
          fail(escape, "invalid escape '\\" + shown + "' in string");
        }
      }
    }
  }

  JsonValue parse_number() {
    const SourceLocation where = here();
    const size_t start = pos_;
    if (peek() == '-') advance();
    if (!is_digit(peek())) {
      if (peek() == 'I' || peek() == 'N' || peek() == 'i' || peek() == 'n')
        fail(where, "JSON has no NaN or Infinity");
      fail(here(), "expected a digit after '-', found " + found());
    }
    if (peek() == '0' && pos_ + 1 < text_.size() && is_digit(text_[pos_ + 1]))
      fail(where, "leading zeros are not allowed in JSON numbers");
    while (is_digit(peek())) advance();
    if (peek() == '.') {
      advance();
      if (!is_digit(peek())) fail(here(), "expected a digit after '.', found " + found());
      while (is_digit(peek())) advance();
    }
    if (peek() == 'e' || peek() == 'E') {
      advance();
      if (peek() == '+' || peek() == '-') advance();
      if (!is_digit(peek())) fail(here(), "expected a digit in the exponent, found " + found());
      while (is_digit(peek())) advance();
    }
    const std::string_view text = text_.substr(start, pos_ - start);
    double value = 0.0;
    const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
    if (result.ec == std::errc::result_out_of_range) {
      // from_chars reports underflow and overflow alike; underflow to zero is harmless.
      if (overflows(text))
        fail(where, "number " + std::string(text) + " is out of range (it overflows to infinity)");
      value = text[0] == '-' ? -0.0 : 0.0;
    } else if (!std::isfinite(value)) {
      fail(where, "number " + std::string(text) + " is out of range (it overflows to infinity)");
    }
    return JsonValue::make_number(value, where, std::string(text));
  }

  // Whether a syntactically valid JSON number text is too large (rather than too small) for a
  // double: its decimal exponent is positive.
  static bool overflows(std::string_view text) {
    size_t i = text[0] == '-' ? 1 : 0;
    long exponent10 = 0;
    bool seen_nonzero = false;
    long digits_before_point = 0, leading_zeros_after_point = 0;
    for (; i < text.size() && is_digit(text[i]); ++i) {
      if (text[i] != '0') seen_nonzero = true;
      if (seen_nonzero) ++digits_before_point;
    }
    if (i < text.size() && text[i] == '.') {
      for (++i; i < text.size() && is_digit(text[i]); ++i) {
        if (!seen_nonzero && text[i] == '0')
          ++leading_zeros_after_point;
        else
          seen_nonzero = true;
      }
    }
    if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
      long e = 0;
      std::from_chars(text.data() + i + 1 + (text[i + 1] == '+'), text.data() + text.size(), e);
      exponent10 = e;
    }
    const long magnitude = digits_before_point > 0 ? exponent10 + digits_before_point - 1
                                                   : exponent10 - leading_zeros_after_point - 1;
    return magnitude > 0;
  }

  JsonValue parse_word() {
    const SourceLocation where = here();
    const size_t start = pos_;
    while (!at_end() && is_word_char(peek())) advance();
    const std::string_view word = text_.substr(start, pos_ - start);
    if (word == "true") return JsonValue::make_bool(true, where);
    if (word == "false") return JsonValue::make_bool(false, where);
    if (word == "null") return JsonValue::make_null(where);
    if (word == "NaN" || word == "nan" || word == "Infinity" || word == "inf" || word == "infinity")
      fail(where, "JSON has no NaN or Infinity, found '" + std::string(word) + "'");
    fail(where, "expected a JSON value, found '" + std::string(word) + "'" +
                    (word == "True" || word == "False" || word == "None"
                         ? " (JSON literals are true, false and null)"
                         : ""));
  }

  std::string_view text_;
  const std::string& file_;
  size_t pos_ = 0;
  int line_ = 1;
  int col_ = 1;
  int depth_ = 0;
};

}  // namespace

JsonValue parse_json(std::string_view text, const std::string& file_name, int first_column) {
  return Parser(text, file_name, first_column).parse_document();
}

}  // namespace lmm
