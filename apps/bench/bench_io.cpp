// The bench's files (declared in bench_runner.h): bench.csv and bench.json of the rows, and
// limits.csv of the raw Embree rates.

#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "apps/bench/bench_runner.h"
#include "core/error.h"
#include "core/json.h"

namespace lmm {

void write_limits_csv(const std::string& path, const std::vector<BenchLimit>& limits) {
  std::ofstream out(path);
  if (!out) throw IoError("cannot write " + path);
  out << "scene,kind,method,mrays_per_s\n";
  for (const BenchLimit& l : limits)
    out << fmt::format("{},{},{},{:.6g}\n", l.scene, l.kind, l.method, l.mrays_per_s);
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
    // The method may hold commas ("M=256, kt filter"): scene and kind first, rate last.
    const size_t a = line.find(','), b = line.find(',', a + 1), z = line.rfind(',');
    if (a == std::string::npos || b == std::string::npos || z <= b)
      throw Error(fmt::format("{}:{}: expected scene,kind,method,mrays_per_s", path, number));
    try {
      out.push_back({line.substr(0, a), line.substr(a + 1, b - a - 1),
                     line.substr(b + 1, z - b - 1), std::stod(line.substr(z + 1))});
    } catch (const std::exception&) {
      throw Error(fmt::format("{}:{}: bad rate", path, number));
    }
  }
  return out;
}

namespace {

const char* kColumns =
    "sweep,scene,method,shadows,triangles,lights,width,height,step,kl,load_s,build_s,"
    "preprocess_s,render_s,total_s,rays,segments,rmse,rel_mse,psnr_db,max_err,peak_rss_bytes,"
    "repeats,intersect_rays,shadow_rays,lattice_points";

}  // namespace

void write_bench_csv(const std::string& path, const std::vector<BenchRow>& rows) {
  std::ofstream out(path);
  if (!out) throw IoError("cannot write " + path);
  out << kColumns << "\n";
  for (const BenchRow& r : rows)
    out << fmt::format("{},{},{},{},{},{},{},{},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{},{},"
                       "{:.6g},{:.6g},{:.6g},{:.6g},{},{},{},{},{}\n",
                       r.sweep, r.scene, r.method, r.shadows, r.triangles, r.lights, r.width,
                       r.height, r.step, r.kl, r.load_s, r.build_s, r.preprocess_s, r.render_s,
                       r.total_s, r.rays, r.segments, r.rmse, r.rel_mse, r.psnr_db, r.max_err,
                       r.peak_rss_bytes, r.repeats, r.intersect_rays, r.shadow_rays,
                       r.lattice_points);
  if (!out) throw IoError("cannot write " + path);
}

void write_bench_json(const std::string& path, const std::vector<BenchRow>& rows) {
  JsonValue list = JsonValue::make_array();
  for (const BenchRow& r : rows) {
    // A PSNR of +inf (identical images) is not JSON: make_json gives null.
    list.append(make_json_object({{"sweep", make_json(r.sweep)},
                                  {"scene", make_json(r.scene)},
                                  {"method", make_json(r.method)},
                                  {"shadows", make_json(r.shadows)},
                                  {"triangles", make_json(r.triangles)},
                                  {"lights", make_json(r.lights)},
                                  {"width", make_json(r.width)},
                                  {"height", make_json(r.height)},
                                  {"step", make_json(r.step)},
                                  {"kl", make_json(r.kl)},
                                  {"load_s", make_json(r.load_s)},
                                  {"build_s", make_json(r.build_s)},
                                  {"preprocess_s", make_json(r.preprocess_s)},
                                  {"render_s", make_json(r.render_s)},
                                  {"total_s", make_json(r.total_s)},
                                  {"rays", make_json(r.rays)},
                                  {"segments", make_json(r.segments)},
                                  {"rmse", make_json(r.rmse)},
                                  {"rel_mse", make_json(r.rel_mse)},
                                  {"psnr_db", make_json(r.psnr_db)},
                                  {"max_err", make_json(r.max_err)},
                                  {"peak_rss_bytes", make_json(r.peak_rss_bytes)},
                                  {"repeats", make_json(r.repeats)},
                                  {"intersect_rays", make_json(r.intersect_rays)},
                                  {"shadow_rays", make_json(r.shadow_rays)},
                                  {"lattice_points", make_json(r.lattice_points)}}));
  }
  std::ofstream out(path);
  if (!out) throw IoError("cannot write " + path);
  out << list.dump(1) << "\n";
}

std::vector<BenchRow> read_bench_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError("cannot read " + path);
  std::string line;
  if (!std::getline(in, line) || line != kColumns)
    throw Error(path + ":1: not a bench CSV (expected the header '" + std::string(kColumns) + "')");
  std::vector<BenchRow> rows;
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    if (f.size() != 26)
      throw Error(fmt::format("{}:{}: expected 26 columns, found {}", path, number, f.size()));
    try {
      BenchRow r;
      r.sweep = f[0];
      r.scene = f[1];
      r.method = f[2];
      r.shadows = f[3];
      r.triangles = std::stoull(f[4]);
      r.lights = std::stoull(f[5]);
      r.width = std::stoi(f[6]);
      r.height = std::stoi(f[7]);
      r.step = std::stod(f[8]);
      r.kl = std::stod(f[9]);
      r.load_s = std::stod(f[10]);
      r.build_s = std::stod(f[11]);
      r.preprocess_s = std::stod(f[12]);
      r.render_s = std::stod(f[13]);
      r.total_s = std::stod(f[14]);
      r.rays = std::stoull(f[15]);
      r.segments = std::stoull(f[16]);
      r.rmse = std::stod(f[17]);
      r.rel_mse = std::stod(f[18]);
      r.psnr_db = std::stod(f[19]);
      r.max_err = std::stod(f[20]);
      r.peak_rss_bytes = std::stoull(f[21]);
      r.repeats = std::stoi(f[22]);
      r.intersect_rays = std::stoull(f[23]);
      r.shadow_rays = std::stoull(f[24]);
      r.lattice_points = std::stoull(f[25]);
      rows.push_back(std::move(r));
    } catch (const std::exception& e) {
      throw Error(fmt::format("{}:{}: bad number in bench row ({})", path, number, e.what()));
    }
  }
  return rows;
}

}  // namespace lmm
