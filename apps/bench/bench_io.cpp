// The bench's files (declared in bench_runner.h): bench.csv and bench.json of the rows, and
// limits.csv of the raw Embree rates.

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <type_traits>
#include <variant>

#include "apps/bench/bench_runner.h"
#include "apps/bench/csv.h"
#include "core/error.h"
#include "core/json.h"

namespace lmm {

void write_limits_csv(const std::string& path, const std::vector<BenchLimit>& limits) {
  std::ofstream out(path);
  if (!out) throw IoError("cannot write " + path);
  out << "scene,kind,method,mrays_per_s\n";
  for (const BenchLimit& l : limits)
    out << fmt::format("{},{},{},{:.6g}\n", csv_field(l.scene), csv_field(l.kind),
                       csv_field(l.method), l.mrays_per_s);
  if (!out) throw IoError("cannot write " + path);
}

std::vector<BenchLimit> read_limits_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError("cannot read " + path);
  std::string line;
  std::getline(in, line);
  std::vector<BenchLimit> out;
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    const std::string where = fmt::format("{}:{}", path, number);
    const std::vector<std::string> f = split_csv_line(line, where);
    if (f.size() != 4) throw Error(where + ": expected scene,kind,method,mrays_per_s");
    try {
      out.push_back({f[0], f[1], f[2], std::stod(f[3])});
    } catch (const std::exception&) {
      throw Error(where + ": bad rate");
    }
  }
  return out;
}

namespace {

// bench.csv's columns, in file order, each bound to its BenchRow member: the CSV writer and
// reader and the JSON writer all follow this one list.
using Member = std::variant<std::string BenchRow::*, uint64_t BenchRow::*, int BenchRow::*,
                            double BenchRow::*>;
struct Column {
  const char* name;
  Member member;
  bool required;  // in every bench.csv ever written; the others default when absent
};

const std::vector<Column>& columns() {
  static const std::vector<Column> list = {
      {"sweep", &BenchRow::sweep, true},
      {"scene", &BenchRow::scene, true},
      {"method", &BenchRow::method, true},
      {"shadows", &BenchRow::shadows, true},
      {"triangles", &BenchRow::triangles, true},
      {"lights", &BenchRow::lights, true},
      {"width", &BenchRow::width, true},
      {"height", &BenchRow::height, true},
      {"step", &BenchRow::step, true},
      {"kl", &BenchRow::kl, true},
      {"load_s", &BenchRow::load_s, true},
      {"build_s", &BenchRow::build_s, true},
      {"preprocess_s", &BenchRow::preprocess_s, true},
      {"render_s", &BenchRow::render_s, true},
      {"total_s", &BenchRow::total_s, true},
      {"rays", &BenchRow::rays, true},
      {"segments", &BenchRow::segments, true},
      {"rmse", &BenchRow::rmse, true},
      {"rel_mse", &BenchRow::rel_mse, true},
      {"psnr_db", &BenchRow::psnr_db, true},
      {"max_err", &BenchRow::max_err, true},
      {"peak_rss_bytes", &BenchRow::peak_rss_bytes, true},
      {"repeats", &BenchRow::repeats, true},
      {"intersect_rays", &BenchRow::intersect_rays, true},
      {"shadow_rays", &BenchRow::shadow_rays, true},
      {"lattice_points", &BenchRow::lattice_points, true},
      {"build_min_s", &BenchRow::build_min_s, false},
      {"build_max_s", &BenchRow::build_max_s, false},
      {"preprocess_min_s", &BenchRow::preprocess_min_s, false},
      {"preprocess_max_s", &BenchRow::preprocess_max_s, false},
      {"render_min_s", &BenchRow::render_min_s, false},
      {"render_max_s", &BenchRow::render_max_s, false},
      {"total_min_s", &BenchRow::total_min_s, false},
      {"total_max_s", &BenchRow::total_max_s, false},
      {"others_cpu", &BenchRow::others_cpu, false},
      {"reruns", &BenchRow::reruns, false},
      {"light_samples", &BenchRow::light_samples, false},
      {"frames", &BenchRow::frames, false},
  };
  return list;
}

std::string cell_text(const BenchRow& row, const Member& member) {
  return std::visit(
      [&](auto pointer) -> std::string {
        const auto& value = row.*pointer;
        using T = std::decay_t<decltype(value)>;
        if constexpr (std::is_same_v<T, std::string>)
          return csv_field(value);
        else if constexpr (std::is_same_v<T, double>)
          return fmt::format("{:.6g}", value);
        else
          return std::to_string(value);
      },
      member);
}

void parse_cell(BenchRow& row, const Member& member, const std::string& text) {
  std::visit(
      [&](auto pointer) {
        auto& value = row.*pointer;
        using T = std::decay_t<decltype(value)>;
        size_t used = 0;
        if constexpr (std::is_same_v<T, std::string>) {
          value = text;
          used = text.size();
        } else if constexpr (std::is_same_v<T, double>) {
          value = std::stod(text, &used);
        } else if constexpr (std::is_same_v<T, int>) {
          value = std::stoi(text, &used);
        } else {
          if (!text.empty() && text[0] == '-') throw std::invalid_argument("negative count");
          value = std::stoull(text, &used);
        }
        if (used != text.size()) throw std::invalid_argument("trailing characters");
      },
      member);
}

JsonValue cell_json(const BenchRow& row, const Member& member) {
  // A PSNR of +inf (identical images) is not JSON: make_json gives null.
  return std::visit([&](auto pointer) { return make_json(row.*pointer); }, member);
}

}  // namespace

void write_bench_csv(const std::string& path, const std::vector<BenchRow>& rows) {
  std::ofstream out(path);
  if (!out) throw IoError("cannot write " + path);
  std::string header;
  for (const Column& c : columns()) header += (header.empty() ? "" : ",") + std::string(c.name);
  out << header << "\n";
  for (const BenchRow& r : rows) {
    std::string line;
    for (size_t i = 0; i < columns().size(); ++i)
      line += (i ? "," : "") + cell_text(r, columns()[i].member);
    out << line << "\n";
  }
  if (!out) throw IoError("cannot write " + path);
}

void write_bench_json(const std::string& path, const std::vector<BenchRow>& rows) {
  JsonValue list = JsonValue::make_array();
  for (const BenchRow& r : rows) {
    JsonValue fields = JsonValue::make_object();
    for (const Column& c : columns()) fields.set(c.name, cell_json(r, c.member));
    list.append(std::move(fields));
  }
  std::ofstream out(path);
  if (!out) throw IoError("cannot write " + path);
  out << list.dump(1) << "\n";
}

std::vector<BenchRow> read_bench_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError("cannot read " + path);
  std::string line;
  if (!std::getline(in, line)) throw Error(path + ":1: not a bench CSV (empty file)");
  // The header says which column is where: files from before a column existed still read.
  const std::vector<std::string> header = split_csv_line(line, path + ":1");
  std::vector<const Column*> by_position;
  for (const std::string& name : header) {
    const Column* found = nullptr;
    for (const Column& c : columns())
      if (name == c.name) found = &c;
    if (!found) throw Error(path + ":1: not a bench CSV (unknown column '" + name + "')");
    by_position.push_back(found);
  }
  for (const Column& c : columns())
    if (c.required && std::find(by_position.begin(), by_position.end(), &c) == by_position.end())
      throw Error(path + ":1: not a bench CSV (no column '" + std::string(c.name) + "')");
  std::vector<BenchRow> rows;
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    const std::string where = fmt::format("{}:{}", path, number);
    const std::vector<std::string> f = split_csv_line(line, where);
    if (f.size() != by_position.size())
      throw Error(fmt::format("{}: expected {} columns, found {}", where, by_position.size(),
                              f.size()));
    BenchRow r;
    for (size_t i = 0; i < f.size(); ++i) {
      try {
        parse_cell(r, by_position[i]->member, f[i]);
      } catch (const std::exception&) {
        throw Error(fmt::format("{}: bad value '{}' in column {}", where, f[i],
                                by_position[i]->name));
      }
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace lmm
