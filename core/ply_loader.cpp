// PLY reader. The whole file is read in one block and parsed in memory: binary bodies are decoded
// with memcpy per value, ascii bodies with std::from_chars, both without per-value allocation.

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/json.h"
#include "core/mesh_io.h"

namespace lmm {

namespace {

enum class PlyType : uint8_t { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };
enum class PlyFormat { Ascii, BinaryLittleEndian, BinaryBigEndian };

size_t size_of(PlyType t) {
  static constexpr size_t kSizes[] = {1, 1, 2, 2, 4, 4, 4, 8};  // in PlyType order
  return kSizes[static_cast<size_t>(t)];
}

bool is_integer(PlyType t) { return t != PlyType::Float32 && t != PlyType::Float64; }

bool parse_type(std::string_view name, PlyType& type) {
  static constexpr struct {
    std::string_view name;
    PlyType type;
  } kTypes[] = {
      {"char", PlyType::Int8},      {"int8", PlyType::Int8},       {"uchar", PlyType::UInt8},
      {"uint8", PlyType::UInt8},    {"short", PlyType::Int16},     {"int16", PlyType::Int16},
      {"ushort", PlyType::UInt16},  {"uint16", PlyType::UInt16},   {"int", PlyType::Int32},
      {"int32", PlyType::Int32},    {"uint", PlyType::UInt32},     {"uint32", PlyType::UInt32},
      {"float", PlyType::Float32},  {"float32", PlyType::Float32}, {"double", PlyType::Float64},
      {"float64", PlyType::Float64}};
  for (const auto& t : kTypes)
    if (t.name == name) {
      type = t.type;
      return true;
    }
  return false;
}

// What a scalar property feeds.
enum Slot : int8_t { kSkip = -1, kX, kY, kZ, kNx, kNy, kNz };

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::Float32;
  bool is_list = false;
  PlyType count_type = PlyType::UInt8;
  Slot slot = kSkip;
  bool face_indices = false;
};

struct PlyElement {
  std::string name;
  size_t count = 0;
  std::vector<PlyProperty> properties;
  int line = 0;
  int count_column = 0;
};

struct Token {
  std::string_view text;
  int column = 0;
};

std::vector<Token> split_line(std::string_view line) {
  std::vector<Token> tokens;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) tokens.push_back({line.substr(start, i - start), static_cast<int>(start) + 1});
  }
  return tokens;
}

class PlyReader {
 public:
  PlyReader(std::string path, std::string data) : path_(std::move(path)), data_(std::move(data)) {}

  TriangleMesh read() {
    parse_header();
    mesh_.name = std::filesystem::path(path_).stem().string();
    mesh_.where = {path_, 0, 0};
    mesh_.resize_vertices(vertex_count_);
    if (has_normals_) mesh_.normals.assign(3 * vertex_count_, 0.0f);
    mesh_.indices.reserve(3 * face_count_);
    for (const PlyElement& element : elements_) {
      if (format_ == PlyFormat::Ascii)
        read_ascii(element);
      else
        read_binary(element);
    }
    return std::move(mesh_);
  }

 private:
  [[noreturn]] void fail(int line, int column, const std::string& message) const {
    throw SceneError({path_, line, column}, message);
  }

  void parse_header() {
    size_t pos = 0;
    int line = 0;
    bool seen_format = false;
    for (;;) {
      if (pos >= data_.size()) fail(line, 0, "PLY header has no 'end_header' line");
      const size_t nl = data_.find('\n', pos);
      const size_t end = nl == std::string::npos ? data_.size() : nl;
      const std::string_view text = std::string_view(data_).substr(pos, end - pos);
      pos = nl == std::string::npos ? data_.size() : nl + 1;
      ++line;
      const std::vector<Token> tokens = split_line(text);
      if (line == 1) {
        if (tokens.size() != 1 || tokens[0].text != "ply")
          fail(1, 1, "not a PLY file: the first line must be 'ply'");
        continue;
      }
      if (tokens.empty()) continue;
      const std::string_view keyword = tokens[0].text;
      auto need = [&](size_t n, const char* form) {
        if (tokens.size() != n)
          fail(line, tokens[0].column, std::string("expected '") + form + "' in PLY header");
      };
      if (keyword == "comment" || keyword == "obj_info") continue;
      if (keyword == "end_header") {
        if (!seen_format) fail(line, 1, "PLY header has no 'format' line");
        body_ = pos;
        body_line_ = line + 1;
        break;
      }
      if (keyword == "format") {
        need(3, "format ascii|binary_little_endian|binary_big_endian 1.0");
        if (tokens[1].text == "ascii")
          format_ = PlyFormat::Ascii;
        else if (tokens[1].text == "binary_little_endian")
          format_ = PlyFormat::BinaryLittleEndian;
        else if (tokens[1].text == "binary_big_endian")
          format_ = PlyFormat::BinaryBigEndian;
        else
          fail(line, tokens[1].column, "unknown PLY format '" + std::string(tokens[1].text) + "'");
        if (tokens[2].text != "1.0")
          fail(line, tokens[2].column,
               "unsupported PLY version '" + std::string(tokens[2].text) + "'");
        seen_format = true;
      } else if (keyword == "element") {
        need(3, "element NAME COUNT");
        PlyElement element;
        element.name = std::string(tokens[1].text);
        element.line = line;
        element.count_column = tokens[2].column;
        const auto r = std::from_chars(
            tokens[2].text.data(), tokens[2].text.data() + tokens[2].text.size(), element.count);
        if (r.ec != std::errc() || r.ptr != tokens[2].text.data() + tokens[2].text.size())
          fail(line, tokens[2].column,
               "element count must be a non-negative integer, found '" +
                   std::string(tokens[2].text) + "'");
        elements_.push_back(std::move(element));
      } else if (keyword == "property") {
        if (elements_.empty()) fail(line, 1, "PLY 'property' before any 'element'");
        PlyProperty p;
        size_t type_at = 1;
        if (tokens.size() > 1 && tokens[1].text == "list") {
          need(5, "property list COUNT_TYPE ITEM_TYPE NAME");
          p.is_list = true;
          if (!parse_type(tokens[2].text, p.count_type) || !is_integer(p.count_type))
            fail(line, tokens[2].column,
                 "invalid PLY list count type '" + std::string(tokens[2].text) + "'");
          type_at = 3;
        } else {
          need(3, "property TYPE NAME");
        }
        if (!parse_type(tokens[type_at].text, p.type))
          fail(line, tokens[type_at].column,
               "unknown PLY property type '" + std::string(tokens[type_at].text) + "'");
        p.name = std::string(tokens[type_at + 1].text);
        add_property(elements_.back(), std::move(p), line, tokens[type_at].column);
      } else {
        // Some exporters (Blender 2.4x) write free text without "comment". Ignore such lines, but
        // not a misspelt keyword, which would otherwise fail later in a confusing way.
        static constexpr std::string_view kKeywords[] = {"format",  "element",  "property",
                                                         "comment", "obj_info", "end_header"};
        const std::string suggestion = closest_match(keyword, kKeywords);
        if (!suggestion.empty())
          fail(line, tokens[0].column,
               "unknown '" + std::string(keyword) + "' in PLY header (did you mean '" + suggestion +
                   "'?)");
      }
    }
    finish_header();
  }

  void add_property(PlyElement& element, PlyProperty p, int line, int column) {
    if (element.name == "vertex" && !p.is_list) {
      static constexpr std::string_view kNames[] = {"x", "y", "z", "nx", "ny", "nz"};
      for (int8_t s = 0; s < 6; ++s)
        if (p.name == kNames[s]) p.slot = static_cast<Slot>(s);
    }
    if (element.name == "face" && p.is_list &&
        (p.name == "vertex_indices" || p.name == "vertex_index")) {
      if (!is_integer(p.type))
        fail(line, column,
             "face indices must have an integer type, found '" + p.name + "' of a float type");
      p.face_indices = true;
    }
    element.properties.push_back(std::move(p));
  }

  void finish_header() {
    const PlyElement* vertices = nullptr;
    const PlyElement* faces = nullptr;
    for (const PlyElement& e : elements_) {
      if (e.name == "vertex" && !vertices) vertices = &e;
      if (e.name == "face" && !faces) faces = &e;
    }
    if (!vertices) fail(0, 0, "PLY file has no 'vertex' element");
    if (!faces) fail(0, 0, "PLY file has no 'face' element (a point cloud cannot be rendered)");
    bool slots[6] = {};
    for (const PlyProperty& p : vertices->properties)
      if (p.slot != kSkip) slots[p.slot] = true;
    for (int s = 0; s < 3; ++s)
      if (!slots[s])
        fail(vertices->line, 1,
             std::string("PLY vertex element has no '") + "xyz"[s] + "' property");
    has_normals_ = slots[kNx] && slots[kNy] && slots[kNz];
    bool indices = false;
    for (const PlyProperty& p : faces->properties) indices = indices || p.face_indices;
    if (!indices) fail(faces->line, 1, "PLY face element has no 'vertex_indices' list property");
    if (vertices->count > 0xFFFFFFFFull)
      fail(vertices->line, 1, "too many vertices for 32-bit indices");
    check_counts_fit_file();
    vertex_count_ = vertices->count;
    face_count_ = faces->count;
  }

  // The fewest bytes one item of `element` can take in the body: a binary scalar its size and
  // a list its count (an empty list); an ASCII value one character and one separator.
  size_t min_item_bytes(const PlyElement& element) const {
    size_t bytes = 0;
    for (const PlyProperty& p : element.properties)
      bytes += format_ == PlyFormat::Ascii ? 2 : size_of(p.is_list ? p.count_type : p.type);
    return bytes;
  }

  // The header's counts are checked against the bytes that follow it before anything is
  // allocated: a 37 KB file claiming 1e8 vertices would otherwise reserve gigabytes first and
  // fail on the truncated body afterwards.
  void check_counts_fit_file() const {
    // An ASCII file's last value needs no separator after it.
    const size_t available = data_.size() - body_ + (format_ == PlyFormat::Ascii ? 1 : 0);
    size_t needed = 0;
    for (const PlyElement& e : elements_) {
      const size_t per_item = min_item_bytes(e);
      if (per_item == 0) {
        if (e.count > 0)
          fail(e.line, e.count_column,
               "PLY element '" + e.name + "' has no properties but a count of " +
                   std::to_string(e.count));
        continue;
      }
      const size_t left = available - std::min(needed, available);
      if (e.count > left / per_item) {
        std::ostringstream os;
        os << "PLY element '" << e.name << "' declares " << e.count << " items of at least "
           << per_item << " bytes each, but only " << left << " bytes of the file's "
           << data_.size() << " are left for it (the header's count is larger than the file)";
        fail(e.line, e.count_column, os.str());
      }
      needed += e.count * per_item;
    }
  }

  // One vertex property value arrived.
  void store(Slot slot, size_t vertex, double value) {
    if (slot <= kZ)
      mesh_.positions()[3 * vertex + static_cast<size_t>(slot)] = static_cast<float>(value);
    else if (has_normals_)
      mesh_.normals[3 * vertex + static_cast<size_t>(slot - kNx)] = static_cast<float>(value);
  }

  // One polygon arrived; `where` describes it for errors.
  template <typename Fail>
  void add_polygon(const int64_t* corners, size_t n, size_t face, const Fail& fail_at) {
    for (size_t i = 0; i < n; ++i)
      if (corners[i] < 0 || static_cast<uint64_t>(corners[i]) >= vertex_count_)
        fail_at("face " + std::to_string(face) + " refers to vertex " + std::to_string(corners[i]) +
                ", but the file has " + std::to_string(vertex_count_) + " vertices");
    for (size_t i = 1; i + 1 < n; ++i) {
      mesh_.indices.push_back(static_cast<uint32_t>(corners[0]));
      mesh_.indices.push_back(static_cast<uint32_t>(corners[i]));
      mesh_.indices.push_back(static_cast<uint32_t>(corners[i + 1]));
    }
  }

  // ---------------------------------------------------------------------------------- binary

  template <typename T>
  T load(const char* p) const {
    T v;
    if (!swap_) {
      std::memcpy(&v, p, sizeof v);
      return v;
    }
    char bytes[sizeof(T)];
    for (size_t i = 0; i < sizeof(T); ++i) bytes[i] = p[sizeof(T) - 1 - i];
    std::memcpy(&v, bytes, sizeof v);
    return v;
  }

  // A value of file type t converted to R (double for coordinates, int64_t for indices).
  template <typename R>
  R load_as(const char* p, PlyType t) const {
    switch (t) {
      case PlyType::Int8:
        return static_cast<R>(load<int8_t>(p));
      case PlyType::UInt8:
        return static_cast<R>(load<uint8_t>(p));
      case PlyType::Int16:
        return static_cast<R>(load<int16_t>(p));
      case PlyType::UInt16:
        return static_cast<R>(load<uint16_t>(p));
      case PlyType::Int32:
        return static_cast<R>(load<int32_t>(p));
      case PlyType::UInt32:
        return static_cast<R>(load<uint32_t>(p));
      case PlyType::Float32:
        return static_cast<R>(load<float>(p));
      case PlyType::Float64:
        return static_cast<R>(load<double>(p));
    }
    return R{};
  }

  void read_binary(const PlyElement& element) {
    swap_ = (format_ == PlyFormat::BinaryBigEndian) != (std::endian::native == std::endian::big);
    const char* const end = data_.data() + data_.size();
    const char* p = data_.data() + body_;
    const bool is_vertex = element.name == "vertex" && !vertices_read_;
    const bool is_face = element.name == "face" && !faces_read_;
    auto truncated = [&](size_t item) {
      fail(0, 0,
           "PLY file ends inside element '" + element.name + "' (item " + std::to_string(item) +
               " of " + std::to_string(element.count) + ")");
    };
    std::vector<int64_t> corners;
    for (size_t item = 0; item < element.count; ++item) {
      for (const PlyProperty& prop : element.properties) {
        if (!prop.is_list) {
          const size_t size = size_of(prop.type);
          if (static_cast<size_t>(end - p) < size) truncated(item);
          if (is_vertex && prop.slot != kSkip)
            store(prop.slot, item, load_as<double>(p, prop.type));
          p += size;
          continue;
        }
        const size_t count_size = size_of(prop.count_type);
        if (static_cast<size_t>(end - p) < count_size) truncated(item);
        const int64_t n = load_as<int64_t>(p, prop.count_type);
        p += count_size;
        const size_t item_size = size_of(prop.type);
        if (n < 0 || static_cast<uint64_t>(end - p) / item_size < static_cast<uint64_t>(n))
          truncated(item);
        if (is_face && prop.face_indices) {
          corners.resize(static_cast<size_t>(n));
          for (int64_t i = 0; i < n; ++i)
            corners[static_cast<size_t>(i)] = load_as<int64_t>(p + i * item_size, prop.type);
          add_polygon(corners.data(), corners.size(), item,
                      [&](const std::string& m) { fail(0, 0, m); });
        }
        p += static_cast<size_t>(n) * item_size;
      }
    }
    body_ = static_cast<size_t>(p - data_.data());
    vertices_read_ = vertices_read_ || is_vertex;
    faces_read_ = faces_read_ || is_face;
  }

  // ----------------------------------------------------------------------------------- ascii

  // The next whitespace-separated token of the body, tracking lines for messages.
  Token next_token(const PlyElement& element, size_t item) {
    const char* const end = data_.data() + data_.size();
    const char* p = data_.data() + body_;
    while (p < end && (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n')) {
      if (*p == '\n') {
        ++body_line_;
        line_start_ = static_cast<size_t>(p + 1 - data_.data());
      }
      ++p;
    }
    if (p == end)
      fail(body_line_, 0,
           "PLY file ends inside element '" + element.name + "' (item " + std::to_string(item) +
               " of " + std::to_string(element.count) + ")");
    const char* start = p;
    while (p < end && *p != ' ' && *p != '\t' && *p != '\r' && *p != '\n') ++p;
    body_ = static_cast<size_t>(p - data_.data());
    return {std::string_view(start, static_cast<size_t>(p - start)),
            static_cast<int>(static_cast<size_t>(start - data_.data()) - line_start_) + 1};
  }

  double ascii_double(const Token& t, const PlyProperty& prop, const PlyElement& element,
                      size_t item) {
    double v = 0.0;
    const auto r = std::from_chars(t.text.data(), t.text.data() + t.text.size(), v);
    if (r.ec != std::errc() || r.ptr != t.text.data() + t.text.size())
      fail(body_line_, t.column,
           "expected a number for property '" + prop.name + "' of " + element.name + " " +
               std::to_string(item) + ", found '" + std::string(t.text) + "'");
    return v;
  }

  int64_t ascii_int(const Token& t, const std::string& what, const PlyElement& element,
                    size_t item) {
    int64_t v = 0;
    const auto r = std::from_chars(t.text.data(), t.text.data() + t.text.size(), v);
    if (r.ec != std::errc() || r.ptr != t.text.data() + t.text.size())
      fail(body_line_, t.column,
           "expected an integer for " + what + " of " + element.name + " " + std::to_string(item) +
               ", found '" + std::string(t.text) + "'");
    return v;
  }

  void read_ascii(const PlyElement& element) {
    if (line_start_ == 0) line_start_ = body_;
    const bool is_vertex = element.name == "vertex" && !vertices_read_;
    const bool is_face = element.name == "face" && !faces_read_;
    std::vector<int64_t> corners;
    for (size_t item = 0; item < element.count; ++item) {
      for (const PlyProperty& prop : element.properties) {
        if (!prop.is_list) {
          const Token t = next_token(element, item);
          if (is_vertex && prop.slot != kSkip)
            store(prop.slot, item, ascii_double(t, prop, element, item));
          continue;
        }
        const Token count_token = next_token(element, item);
        const int64_t n =
            ascii_int(count_token, "the length of list '" + prop.name + "'", element, item);
        if (n < 0)
          fail(body_line_, count_token.column, "negative list length " + std::to_string(n));
        const bool wanted = is_face && prop.face_indices;
        corners.clear();
        int line = body_line_, column = count_token.column;
        for (int64_t i = 0; i < n; ++i) {
          const Token t = next_token(element, item);
          if (wanted) corners.push_back(ascii_int(t, "'" + prop.name + "'", element, item));
        }
        if (wanted)
          add_polygon(corners.data(), corners.size(), item,
                      [&](const std::string& m) { fail(line, column, m); });
      }
    }
    vertices_read_ = vertices_read_ || is_vertex;
    faces_read_ = faces_read_ || is_face;
  }

  std::string path_;
  std::string data_;
  PlyFormat format_ = PlyFormat::Ascii;
  std::vector<PlyElement> elements_;
  size_t body_ = 0;        // read position in data_
  int body_line_ = 0;      // ascii: line of the read position
  size_t line_start_ = 0;  // ascii: offset where that line starts
  bool swap_ = false;
  bool has_normals_ = false;
  bool vertices_read_ = false, faces_read_ = false;
  size_t vertex_count_ = 0, face_count_ = 0;
  TriangleMesh mesh_;
};

std::string read_whole_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError({path, 0, 0}, "cannot open mesh file");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  std::string data(static_cast<size_t>(size), '\0');
  if (!in.read(data.data(), size)) throw SceneError({path, 0, 0}, "cannot read mesh file");
  return data;
}

}  // namespace

TriangleMesh load_ply(const std::string& path) { return parse_ply(read_whole_file(path), path); }

TriangleMesh parse_ply(std::string data, const std::string& path) {
  return PlyReader(path, std::move(data)).read();
}

}  // namespace lmm
