#include "apps/bench/report_html.h"

#include <fmt/format.h>
#include <unistd.h>

#include <OpenImageIO/imageio.h>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "apps/bench/bench_sheets.h"
#include "core/error.h"
#include "core/image_io.h"
#include "core/json.h"

namespace lmm {

namespace fs = std::filesystem;

namespace {

std::string escape_html(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// `code`, **bold**, ![alt](src) and [text](href); the rest escaped.
std::string inline_html(const std::string& text) {
  std::string out;
  bool bold = false;
  size_t i = 0;
  // "[text](target)" starting at `open` (the '['): its parts, or false.
  const auto bracket = [&](size_t open, std::string& label, std::string& target, size_t& end) {
    const size_t close = text.find("](", open);
    if (close == std::string::npos) return false;
    const size_t paren = text.find(')', close + 2);
    if (paren == std::string::npos) return false;
    label = text.substr(open + 1, close - open - 1);
    target = text.substr(close + 2, paren - close - 2);
    end = paren + 1;
    return true;
  };
  while (i < text.size()) {
    std::string label, target;
    size_t end = 0;
    if (text[i] == '`') {
      const size_t close = text.find('`', i + 1);
      if (close != std::string::npos) {
        out += "<code>" + escape_html(text.substr(i + 1, close - i - 1)) + "</code>";
        i = close + 1;
        continue;
      }
    } else if (text.compare(i, 2, "**") == 0) {
      out += bold ? "</strong>" : "<strong>";
      bold = !bold;
      i += 2;
      continue;
    } else if (text.compare(i, 2, "![") == 0 && bracket(i + 1, label, target, end)) {
      out += "<img src=\"" + escape_html(target) + "\" alt=\"" + escape_html(label) + "\">";
      i = end;
      continue;
    } else if (text[i] == '[' && bracket(i, label, target, end)) {
      out += "<a href=\"" + escape_html(target) + "\">" + inline_html(label) + "</a>";
      i = end;
      continue;
    }
    out += escape_html(std::string(1, text[i]));
    ++i;
  }
  if (bold) out += "</strong>";
  return out;
}

std::vector<std::string> table_cells(const std::string& line) {
  std::vector<std::string> cells;
  std::string trimmed = line.substr(line.find('|') + 1);
  if (!trimmed.empty() && trimmed.back() == '|') trimmed.pop_back();
  std::stringstream ss(trimmed);
  for (std::string cell; std::getline(ss, cell, '|');) {
    const size_t a = cell.find_first_not_of(' '), b = cell.find_last_not_of(' ');
    cells.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
  }
  return cells;
}

size_t indent_of(const std::string& line) { return line.find_first_not_of(' '); }

bool is_list_item(const std::string& line) {
  const size_t i = indent_of(line);
  return i != std::string::npos && line.compare(i, 2, "- ") == 0;
}

}  // namespace

std::string markdown_to_html(const std::string& markdown) {
  std::vector<std::string> lines;
  std::stringstream ss(markdown);
  for (std::string line; std::getline(ss, line);) lines.push_back(line);
  std::ostringstream html;
  size_t i = 0;
  while (i < lines.size()) {
    const std::string& line = lines[i];
    if (line.find_first_not_of(' ') == std::string::npos) {
      ++i;
    } else if (line.rfind("```", 0) == 0) {
      html << "<pre>";
      for (++i; i < lines.size() && lines[i].rfind("```", 0) != 0; ++i)
        html << escape_html(lines[i]) << "\n";
      html << "</pre>\n";
      ++i;
    } else if (line[0] == '#') {
      const size_t level = std::min<size_t>(line.find_first_not_of('#'), 6);
      const std::string title = line.substr(std::min(line.size(), level + 1));
      std::string id;
      for (char c : title)
        if (std::isalnum(static_cast<unsigned char>(c))) id += char(std::tolower(c));
        else if (!id.empty() && id.back() != '-') id += '-';
      html << fmt::format("<h{0} id=\"{1}\">{2}</h{0}>\n", level, id, inline_html(title));
      ++i;
    } else if (line[0] == '|') {
      html << "<table>\n";
      bool header = true;
      for (; i < lines.size() && !lines[i].empty() && lines[i][0] == '|'; ++i) {
        const std::vector<std::string> cells = table_cells(lines[i]);
        if (!cells.empty() && cells[0].rfind("---", 0) == 0) continue;  // the separator row
        html << "<tr>";
        for (const std::string& c : cells)
          html << (header ? "<th>" : "<td>") << inline_html(c) << (header ? "</th>" : "</td>");
        html << "</tr>\n";
        header = false;
      }
      html << "</table>\n";
    } else if (is_list_item(line)) {
      std::vector<size_t> open;  // indents of the open lists
      for (; i < lines.size() && is_list_item(lines[i]); ++i) {
        const size_t indent = indent_of(lines[i]);
        if (open.empty() || indent > open.back()) {
          html << "<ul>";
          open.push_back(indent);
        } else {
          while (open.size() > 1 && indent < open.back()) {
            html << "</li></ul>";
            open.pop_back();
          }
          html << "</li>";
        }
        html << "<li>" << inline_html(lines[i].substr(indent + 2));
      }
      for (; !open.empty(); open.pop_back()) html << "</li></ul>";
      html << "\n";
    } else {
      std::string paragraph;
      for (; i < lines.size() && !lines[i].empty() && lines[i][0] != '#' && lines[i][0] != '|' &&
             !is_list_item(lines[i]) && lines[i].rfind("```", 0) != 0;
           ++i)
        paragraph += (paragraph.empty() ? "" : " ") + lines[i];
      html << "<p>" << inline_html(paragraph) << "</p>\n";
    }
  }
  return html.str();
}

std::array<uint8_t, 4> to_rgbe(float r, float g, float b) {
  const auto clean = [](float v) { return std::isfinite(v) && v > 0.0f ? v : 0.0f; };
  r = clean(r);
  g = clean(g);
  b = clean(b);
  const float largest = std::max({r, g, b});
  if (largest < 1e-32f) return {0, 0, 0, 0};
  int exponent = 0;
  const float mantissa = std::frexp(largest, &exponent);  // largest = mantissa * 2^exponent
  if (exponent > 127) return {255, 255, 255, 255};        // beyond RGBE's range: saturate
  const float scale = mantissa * 256.0f / largest;
  const auto byte = [&](float v) { return uint8_t(std::min(255.0f, std::floor(v * scale))); };
  return {byte(r), byte(g), byte(b), uint8_t(exponent + 128)};
}

std::array<float, 3> from_rgbe(const std::array<uint8_t, 4>& e) {
  if (e[3] == 0) return {0.0f, 0.0f, 0.0f};
  const float f = std::ldexp(1.0f, int(e[3]) - (128 + 8));
  return {(e[0] + 0.5f) * f, (e[1] + 0.5f) * f, (e[2] + 0.5f) * f};
}

std::vector<ViewerConfig> viewer_configs(const fs::path& images_dir, int max_width) {
  std::vector<ViewerConfig> configs;
  std::error_code ec;
  if (!fs::is_directory(images_dir, ec)) return configs;
  std::vector<fs::path> references;
  for (const fs::directory_entry& e : fs::directory_iterator(images_dir)) {
    const std::string name = e.path().filename().string();
    if (name.size() > 9 && name.compare(name.size() - 9, 9, "_rrta.exr") == 0)
      references.push_back(e.path());
  }
  std::sort(references.begin(), references.end());
  for (const fs::path& reference : references) {
    const std::string file = reference.filename().string();
    const std::string stem = file.substr(0, file.size() - 9);
    ViewerConfig c;
    c.name = stem;
    c.title = stem;
    for (const auto& [suffix, label] : std::vector<std::pair<std::string, std::string>>{
             {"_rrta.exr", "RRTA"}, {"_lmm.exr", "LMM"}, {"_sampled.exr", "RRTA, sampled lights"}}) {
      const fs::path path = images_dir / (stem + suffix);
      if (!fs::exists(path)) continue;
      Image image = read_exr(path);
      const int factor = (image.width() + max_width - 1) / max_width;
      c.layers.push_back({label, box_downsample(image, factor)});
    }
    if (c.layers.size() >= 2) configs.push_back(std::move(c));
  }
  return configs;
}

namespace {

std::string base64(const std::string& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const uint32_t a = uint8_t(bytes[i]);
    const uint32_t b = i + 1 < bytes.size() ? uint8_t(bytes[i + 1]) : 0;
    const uint32_t c = i + 2 < bytes.size() ? uint8_t(bytes[i + 2]) : 0;
    const uint32_t n = (a << 16) | (b << 8) | c;
    out += table[(n >> 18) & 63];
    out += table[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? table[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? table[n & 63] : '=';
  }
  return out;
}

// The image as an RGBE PNG data: URI (see the header).
std::string rgbe_png_uri(const Image& image, const fs::path& scratch) {
  const int w = image.width(), h = image.height();
  std::vector<uint8_t> pixels(size_t(2 * w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Rgb c = image.rgb(x, y);
      const std::array<uint8_t, 4> e = to_rgbe(float(c.r), float(c.g), float(c.b));
      uint8_t* left = &pixels[(size_t(y) * 2 * w + x) * 3];
      uint8_t* right = &pixels[(size_t(y) * 2 * w + w + x) * 3];
      for (int k = 0; k < 3; ++k) {
        left[k] = e[k];
        right[k] = e[3];
      }
    }
  auto out = OIIO::ImageOutput::create(scratch.string());
  const OIIO::ImageSpec spec(2 * w, h, 3, OIIO::TypeDesc::UINT8);
  if (!out || !out->open(scratch.string(), spec) ||
      !out->write_image(OIIO::TypeDesc::UINT8, pixels.data()) || !out->close())
    throw IoError("cannot write " + scratch.string());
  std::ifstream in(scratch, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  fs::remove(scratch);
  return "data:image/png;base64," + base64(bytes);
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw IoError("cannot write " + path.string());
}

}  // namespace

std::string write_html_report(const std::string& markdown, const std::vector<ViewerConfig>& configs,
                              const fs::path& out_dir) {
  const fs::path viewer = out_dir / "viewer";
  fs::create_directories(viewer);
  const fs::path scratch = viewer / fmt::format(".scratch_{}.png", ::getpid());

  // A known image the page decodes first: its values must come back within RGBE's precision,
  // which checks the decoder in the browser against this encoder.
  Image probe(4, 1);
  const Rgb probe_values[] = {{0, 0, 0}, {1, 0.5, 0.25}, {90, 3, 0.001}, {1e-4, 2e-4, 4e-4}};
  JsonValue expected = JsonValue::make_array();
  for (int x = 0; x < 4; ++x) {
    probe.set_rgb(x, 0, probe_values[x]);
    for (double v : {probe_values[x].r, probe_values[x].g, probe_values[x].b})
      expected.append(make_json(v));
  }
  std::ostringstream js;
  js << "// Generated by lmm report: the renders of the image viewer (apps/bench/report_html.h).\n";
  js << "window.LMM_PROBE = {width: 4, height: 1, values: " << expected.dump() << ", uri: \""
     << rgbe_png_uri(probe, scratch) << "\"};\n";
  js << "window.LMM_CONFIGS = [\n";
  for (const ViewerConfig& c : configs) {
    js << "{name: " << json_quote(c.name) << ", title: " << json_quote(c.title)
       << ", width: " << c.layers[0].image.width() << ", height: " << c.layers[0].image.height()
       << ", layers: [\n";
    for (const ViewerLayer& l : c.layers)
      js << "  {name: " << json_quote(l.name) << ", uri: \"" << rgbe_png_uri(l.image, scratch)
         << "\"},\n";
    js << "]},\n";
  }
  js << "];\n";
  write_text(viewer / "images.js", js.str());
  write_text(viewer / "viewer.js", kViewerScript);

  std::ostringstream html;
  html << "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
       << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
       << "<title>lmm: measured results</title>\n<style>\n" << kViewerStyle << "</style>\n"
       // Before any other script, so that an error in images.js is recorded too.
       << "<script>window.LMM_ERRORS = [];\n"
          "window.addEventListener('error', (e) => LMM_ERRORS.push(String(e.message || e)));\n"
          "window.addEventListener('unhandledrejection', (e) => LMM_ERRORS.push("
          "'unhandled rejection: ' + String((e.reason && e.reason.message) || e.reason)));"
          "</script>\n"
       << "</head>\n<body data-lmm-status=\"loading\">\n<main>\n"
       << markdown_to_html(markdown);
  html << "<h2 id=\"image-viewer\">Image viewer</h2>\n"
       << "<p>Each configuration's renders at up to 640 pixels wide, decoded from HDR data in "
          "this page: flip between them (keys 1, 2, 3; e for the error map), set the exposure, "
          "and point at a pixel to read every render's linear RGB there. The error map is the "
          "Rec. 709 luminance of |reference - render|, scaled so that 0.1 is full scale at "
          "exposure 0.</p>\n"
       << "<div id=\"viewer\">\n<div class=\"controls\">\n"
       << "<label>Configuration <select id=\"viewer-config\"></select></label>\n"
       << "<span id=\"viewer-layers\"></span>\n"
       << "<label>Exposure <input id=\"viewer-exposure\" type=\"range\" min=\"-8\" max=\"8\" "
          "step=\"0.25\" value=\"0\"> <output id=\"viewer-ev\">0 EV</output></label>\n"
       << "</div>\n<canvas id=\"viewer-canvas\" width=\"1\" height=\"1\"></canvas>\n"
       << "<pre id=\"viewer-readout\">Point at the image.</pre>\n</div>\n"
       << (configs.empty() ? "<p>The bench kept no renders (its images/ folder is empty).</p>\n"
                           : "")
       << "</main>\n<script src=\"viewer/images.js\"></script>\n"
       << "<script src=\"viewer/viewer.js\"></script>\n</body>\n</html>\n";
  const fs::path index = out_dir / "index.html";
  write_text(index, html.str());
  return index.string();
}

}  // namespace lmm
