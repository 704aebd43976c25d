#include "lightmesh/light_mesh_cache.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <type_traits>
#include <vector>

#include "core/error.h"
#include "lightmesh/hash.h"

namespace lmm {
namespace {

constexpr char kMagic[8] = {'L', 'M', 'M', 'L', 'M', 'E', 'S', 'H'};

struct Header {
  char magic[8];
  uint32_t version;
  uint32_t reserved;
  uint64_t key;
  uint64_t payload_size;
  uint64_t payload_checksum;
};
static_assert(sizeof(Header) == 40 && std::is_trivially_copyable_v<Header>);

class Writer {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const unsigned char*>(&v);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  template <class T>
  void put_array(const T* data, size_t count) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const unsigned char*>(data);
    bytes_.insert(bytes_.end(), p, p + count * sizeof(T));
  }
  const std::vector<unsigned char>& bytes() const { return bytes_; }

 private:
  std::vector<unsigned char> bytes_;
};

// Reads fields from the payload; any read past its end means inconsistent counts.
class Reader {
 public:
  explicit Reader(const std::vector<unsigned char>& bytes) : bytes_(bytes) {}

  template <class T>
  T get() {
    T v;
    get_array(&v, 1);
    return v;
  }
  template <class T>
  void get_array(T* out, uint64_t count) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (count > (bytes_.size() - pos_) / sizeof(T)) throw Error("contents inconsistent with size");
    // An empty array's data() may be null, and memcpy from or to null is undefined even for 0
    // bytes.
    if (count == 0) return;
    std::memcpy(out, bytes_.data() + pos_, count * sizeof(T));
    pos_ += count * sizeof(T);
  }
  // A count is checked against the bytes left before anything is allocated for it, so a
  // corrupted count cannot make the reader allocate gigabytes.
  uint64_t get_count(size_t element_size) {
    const uint64_t n = get<uint64_t>();
    if (n > (bytes_.size() - pos_) / element_size) throw Error("contents inconsistent with size");
    return n;
  }
  bool at_end() const { return pos_ == bytes_.size(); }

 private:
  const std::vector<unsigned char>& bytes_;
  size_t pos_ = 0;
};

struct BrickRecord {
  BrickKey key;
  uint64_t occupancy;
};

struct SurfaceRecord {
  uint64_t kind;
  double normal[3];
  double offset;
  double tolerance;
  double centre[3];
  double radius;
  uint64_t members;  // Pair: members[0] | members[1] << 16
  double first_max, second_min;
};

uint64_t checksum(const std::vector<unsigned char>& bytes) {
  Hasher64 h;
  h.bytes(bytes.data(), bytes.size());
  return h.digest();
}

std::vector<unsigned char> encode_payload(const LightMesh& mesh) {
  const LightMeshData& d = mesh.data();
  Writer w;
  w.put(d.lattice.step());
  w.put(d.lattice.radius_factor());
  w.put(d.lattice.origin());
  w.put(d.lattice.anchor());
  w.put(d.near_distance);
  w.put(uint64_t(d.channels));
  w.put(uint64_t(d.columns()));
  w.put_array(d.scale.data(), d.scale.size());
  w.put(uint64_t(d.palette.size()));
  w.put_array(d.palette.data(), d.palette.size());
  w.put(uint64_t(d.points.brick_count()));
  for (const Brick& b : d.points.bricks()) w.put(BrickRecord{b.key, b.occupancy});
  w.put(uint64_t(d.values.size()));
  w.put_array(d.values.data(), d.values.size());
  w.put(uint64_t(d.sole.size()));
  w.put_array(d.sole.data(), d.sole.size());
  w.put(uint64_t(d.surfaces.size()));
  for (const SoleSurface& p : d.surfaces)
    w.put(SurfaceRecord{uint64_t(p.kind),
                        {p.normal.x, p.normal.y, p.normal.z},
                        p.offset,
                        p.tolerance,
                        {p.centre.x, p.centre.y, p.centre.z},
                        p.radius,
                        uint64_t(p.members[0]) | uint64_t(p.members[1]) << 16,
                        p.first_max,
                        p.second_min});
  w.put(d.stats.dense_points);
  w.put(d.stats.search_seconds);
  w.put(d.stats.preprocessing_seconds);
  w.put(d.stats.preprocessing_segments);
  return w.bytes();
}

std::string text(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

bool finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

void check_surface(const SoleSurface& p) {
  const bool scalars = std::isfinite(p.offset) && std::isfinite(p.tolerance) &&
                       p.tolerance >= 0.0 && finite(p.normal) && finite(p.centre) &&
                       std::isfinite(p.radius) && std::isfinite(p.first_max) &&
                       std::isfinite(p.second_min);
  if (!scalars) throw Error("a sole surface with a non-finite or negative field");
  switch (p.kind) {
    case SoleSurface::Kind::Plane:
      if (!(std::abs(length(p.normal) - 1.0) <= 1e-9))
        throw Error("a plane sole surface whose normal is not a unit vector");
      break;
    case SoleSurface::Kind::Sphere:
    case SoleSurface::Kind::ConvexMesh:
      if (!(p.radius > 0.0)) throw Error("a sphere or convex sole surface with radius <= 0");
      break;
    case SoleSurface::Kind::Pair:
      if (!(std::abs(length(p.normal) - 1.0) <= 1e-9))
        throw Error("a pair sole surface whose slab normal is not a unit vector");
      break;
  }
}

LightMesh decode_payload(const std::vector<unsigned char>& payload) {
  Reader r(payload);
  const double step = r.get<double>();
  const double radius_factor = r.get<double>();
  const Vec3 origin = r.get<Vec3>();
  if (!finite(origin)) throw Error("the lattice origin is not finite");
  const LatticeAnchor anchor = r.get<LatticeAnchor>();
  // Lattice's own checks (step > 0, kl in range, both finite) throw UsageError, an Error.
  LightMeshData d{Lattice(step, radius_factor, origin, anchor)};
  d.near_distance = r.get<double>();
  if (!std::isfinite(d.near_distance)) throw Error("the near distance is not finite");
  d.channels = r.get<uint64_t>();
  if (d.channels == 0 || d.channels > 64) throw Error("implausible channel count");
  const size_t columns = r.get_count(sizeof(double));
  if (columns % d.channels != 0) throw Error("columns are not a multiple of the channels");
  d.light_count = columns / d.channels;
  d.scale.resize(columns);
  r.get_array(d.scale.data(), columns);
  for (double s : d.scale)
    if (!(std::isfinite(s) && s > 0.0))
      throw Error("a value scale is not finite and > 0: " + text(s));
  d.palette.resize(r.get_count(sizeof(float)));
  // Codes are uint16: a longer palette has entries no value can name.
  if (d.palette.size() > 65536) throw Error("a palette longer than 65536 entries");
  r.get_array(d.palette.data(), d.palette.size());
  for (size_t q = 0; q < d.palette.size(); ++q) {
    const float v = d.palette[q];
    if (!(std::isfinite(v) && v >= 0.0f))
      throw Error("palette entry " + std::to_string(q) + " is not finite and >= 0: " + text(v));
    if (q > 0 && !(d.palette[q - 1] < v))
      throw Error("the palette is not strictly ascending at entry " + std::to_string(q));
  }

  std::vector<Brick> bricks(r.get_count(sizeof(BrickRecord)));
  for (Brick& b : bricks) {
    const BrickRecord rec = r.get<BrickRecord>();
    b.key = rec.key;
    b.occupancy = rec.occupancy;
  }
  d.points = SparseLattice(std::move(bricks));
  d.values.resize(r.get_count(sizeof(uint16_t)));
  r.get_array(d.values.data(), d.values.size());
  d.sole.resize(r.get_count(sizeof(uint16_t)));
  r.get_array(d.sole.data(), d.sole.size());
  d.surfaces.resize(r.get_count(sizeof(SurfaceRecord)));
  for (SoleSurface& p : d.surfaces) {
    const SurfaceRecord rec = r.get<SurfaceRecord>();
    if (rec.kind > uint64_t(SoleSurface::Kind::Pair)) throw Error("unknown surface kind");
    p.kind = SoleSurface::Kind(rec.kind);
    p.normal = {rec.normal[0], rec.normal[1], rec.normal[2]};
    p.offset = rec.offset;
    p.tolerance = rec.tolerance;
    p.centre = {rec.centre[0], rec.centre[1], rec.centre[2]};
    p.radius = rec.radius;
    if (rec.members >> 32) throw Error("pair members out of range");
    p.members[0] = uint16_t(rec.members & 0xFFFF);
    p.members[1] = uint16_t(rec.members >> 16);
    p.first_max = rec.first_max;
    p.second_min = rec.second_min;
    check_surface(p);
  }
  d.stats.dense_points = r.get<uint64_t>();
  d.stats.search_seconds = r.get<double>();
  d.stats.preprocessing_seconds = r.get<double>();
  d.stats.preprocessing_segments = r.get<uint64_t>();
  for (double seconds : {d.stats.search_seconds, d.stats.preprocessing_seconds})
    if (!(std::isfinite(seconds) && seconds >= 0.0))
      throw Error("a recorded time is not finite and >= 0");
  if (!r.at_end()) throw Error("trailing bytes after the payload");
  // Validates the sizes against each other, the surface ids and the codes against the palette.
  return LightMesh(std::move(d));
}

// The payload against the scene it is read for: the key says the inputs were the same, but only
// the contents say what the mesh is.
void check_against(const LightMesh& mesh, const LightMeshCacheExpectation& e) {
  const Lattice& l = mesh.lattice();
  if (l.step() != e.lattice.step() || l.radius_factor() != e.lattice.radius_factor())
    throw Error("its lattice step " + text(l.step()) + " / radius factor " +
                text(l.radius_factor()) + " differ from the scene's " + text(e.lattice.step()) +
                " / " + text(e.lattice.radius_factor()));
  const Vec3 &a = l.origin(), &b = e.lattice.origin();
  if (a.x != b.x || a.y != b.y || a.z != b.z)
    throw Error("its lattice origin (" + text(a.x) + ", " + text(a.y) + ", " + text(a.z) +
                ") differs from the scene's (" + text(b.x) + ", " + text(b.y) + ", " + text(b.z) +
                ")");
  if (!(l.anchor() == e.lattice.anchor()))
    throw Error("its lattice key anchor differs from the scene's");
  if (mesh.data().near_distance != e.near_distance)
    throw Error("its near distance " + text(mesh.data().near_distance) +
                " differs from the scene's " + text(e.near_distance));
  if (mesh.light_count() != e.lights || mesh.channels() != e.channels)
    throw Error("it holds " + std::to_string(mesh.light_count()) + " lights x " +
                std::to_string(mesh.channels()) + " channels, the scene " +
                std::to_string(e.lights) + " x " + std::to_string(e.channels));
  if (e.max_value) {
    const double limit = *e.max_value * (1.0 + 1e-6);
    for (float v : mesh.data().palette)
      if (!(double(v) <= limit))
        throw Error("a palette entry " + text(v) + " exceeds the values' bound " +
                    text(*e.max_value));
    for (size_t c = 0; c < mesh.columns(); ++c)
      if (!(mesh.value_scale(c) <= limit))
        throw Error("a value scale " + text(mesh.value_scale(c)) + " exceeds the values' bound " +
                    text(*e.max_value));
  }
  const Bounds3& box = e.point_bounds;
  bool inside = true;
  mesh.points().for_each_point([&](uint32_t, const LatticeCoord& k) {
    const Vec3 x = l.point(k);
    inside &= x.x >= box.lo.x && x.y >= box.lo.y && x.z >= box.lo.z && x.x <= box.hi.x &&
              x.y <= box.hi.y && x.z <= box.hi.z;
  });
  if (!inside) throw Error("it stores lattice points outside the scene's surfaces' reach");
}

}  // namespace

uint64_t light_mesh_key(const Scene& scene, const Lattice& lattice, std::string_view mode) {
  Hasher64 h;
  h.string("lmm light mesh key v1");
  h.string(mode);
  h.value(lattice.step());
  h.value(lattice.radius_factor());
  h.value(lattice.origin());
  h.value(lattice.anchor().a);
  h.value(lattice.anchor().b);
  h.value(lattice.anchor().c);
  // Straight transmittance reads only positions and kt; refraction also eta, normals, falloff.
  // Only refracted keys hash those, so straight caches written before stay valid.
  const bool with_eta = mode != "straight";
  auto material = [&](uint32_t index) {
    // An out-of-range index is the scene loader's error to report; hash it rather than crash.
    if (index >= scene.materials.size()) {
      h.value(index);
      return;
    }
    h.value(scene.materials[index].kt);
    if (with_eta) h.value(scene.materials[index].eta);
  };
  h.value(uint64_t(scene.lights.size()));
  for (const PointLight& l : scene.lights) {
    h.value(l.position);
    // Refracted values weigh a path's focusing against the light's own falloff (physical weight).
    if (with_eta) h.value(uint8_t(l.falloff));
  }
  auto geometry = [&](const TriangleMesh& m) {
    h.value(uint64_t(m.vertex_count()));
    h.bytes(m.positions().data(), m.positions().size_bytes());
    h.value(uint64_t(m.indices.size()));
    h.bytes(m.indices.data(), m.indices.size() * sizeof(uint32_t));
    // A smooth mesh refracts by its interpolated normals; straight transmittance ignores them.
    if (with_eta) {
      h.value(uint64_t(m.normals.size()));
      h.bytes(m.normals.data(), m.normals.size() * sizeof(float));
    }
  };
  h.value(uint64_t(scene.meshes.size()));
  for (const TriangleMesh& m : scene.meshes) {
    geometry(m);
    material(m.material);
  }
  // Each prototype once, then each placement: a thousand instances hash a thousand transforms.
  // Only scenes with instances hash them, so caches written before instancing stay valid.
  if (!scene.instances.empty()) {
    h.string("instances");
    h.value(uint64_t(scene.prototypes.size()));
    for (const TriangleMesh& m : scene.prototypes) geometry(m);
    h.value(uint64_t(scene.instances.size()));
    for (const MeshInstance& instance : scene.instances) {
      h.value(instance.prototype);
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) h.value(instance.object_to_world.m(r, c));
      material(instance.material);
    }
  }
  h.value(uint64_t(scene.spheres.size()));
  for (const Sphere& s : scene.spheres) {
    h.value(s.centre);
    h.value(s.radius);
    material(s.material);
  }
  return h.digest();
}

uint64_t light_mesh_key(const Scene& scene, const LightMeshSettings& settings,
                        std::string_view mode) {
  return light_mesh_key(scene, Lattice::for_scene(settings, scene.bounds()), mode);
}

void write_light_mesh_cache(const std::string& path, const LightMesh& mesh, uint64_t key) {
  const std::vector<unsigned char> payload = encode_payload(mesh);
  Header header{};
  std::memcpy(header.magic, kMagic, sizeof(kMagic));
  header.version = kLightMeshCacheVersion;
  header.key = key;
  header.payload_size = payload.size();
  header.payload_checksum = checksum(payload);

  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError("cannot write light mesh cache " + temporary);
    out.write(reinterpret_cast<const char*>(&header), sizeof(header));
    out.write(reinterpret_cast<const char*>(payload.data()), std::streamsize(payload.size()));
    out.close();
    if (!out) throw IoError("error writing light mesh cache " + temporary);
  }
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
  if (ec) {
    std::filesystem::remove(temporary, ec);
    throw IoError("cannot move light mesh cache into place at " + path);
  }
}

LightMeshCacheExpectation light_mesh_cache_expectation(const Scene& scene, const Lattice& lattice,
                                                       const LatticeValueSource& source) {
  const double near = near_distance(scene, lattice);
  Bounds3 box = scene.bounds();
  // A needed point lies within r of a surface; the step's slack covers the rounding.
  const double grow = near + lattice.step();
  box.lo = box.lo - Vec3{grow, grow, grow};
  box.hi = box.hi + Vec3{grow, grow, grow};
  return {lattice, near, box, scene.lights.size(), source.channels(), source.max_value()};
}

std::optional<LightMesh> read_light_mesh_cache(const std::string& path, uint64_t expected_key,
                                               std::string* reason,
                                               const LightMeshCacheExpectation* expect) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (reason) *reason = "light mesh cache " + path + " not used: cannot open the file";
    return std::nullopt;
  }
  in.seekg(0, std::ios::end);
  std::vector<unsigned char> file(size_t(std::max<std::streamoff>(in.tellg(), 0)));
  in.seekg(0, std::ios::beg);
  if (!in.read(reinterpret_cast<char*>(file.data()), std::streamsize(file.size()))) {
    if (reason) *reason = "light mesh cache " + path + " not used: read error";
    return std::nullopt;
  }
  return parse_light_mesh_cache(file, path, expected_key, reason, expect);
}

std::optional<LightMesh> parse_light_mesh_cache(std::span<const unsigned char> file,
                                                const std::string& path, uint64_t expected_key,
                                                std::string* reason,
                                                const LightMeshCacheExpectation* expect) {
  auto reject = [&](const std::string& why) -> std::optional<LightMesh> {
    if (reason) *reason = "light mesh cache " + path + " not used: " + why;
    return std::nullopt;
  };
  Header header{};
  if (file.size() < sizeof(header)) return reject("truncated (shorter than the header)");
  std::memcpy(&header, file.data(), sizeof(header));
  if (std::memcmp(header.magic, kMagic, sizeof(kMagic)) != 0)
    return reject("not a light mesh cache file (bad magic)");
  if (header.reserved != 0) return reject("damaged header (reserved field not zero)");
  if (header.version != kLightMeshCacheVersion) {
    std::ostringstream os;
    os << "format version " << header.version << ", this build reads version "
       << kLightMeshCacheVersion;
    return reject(os.str());
  }
  if (header.key != expected_key)
    return reject(
        "key mismatch: it was computed for different geometry, materials, lights, "
        "step, radius or shadow mode");
  if (file.size() - sizeof(header) != header.payload_size) {
    std::ostringstream os;
    os << "size mismatch: " << (file.size() - sizeof(header)) << " payload bytes, header says "
       << header.payload_size << " (truncated or damaged)";
    return reject(os.str());
  }
  const std::vector<unsigned char> payload(file.begin() + sizeof(header), file.end());
  if (checksum(payload) != header.payload_checksum)
    return reject("checksum mismatch (corrupt file)");
  try {
    LightMesh mesh = decode_payload(payload);
    if (expect) check_against(mesh, *expect);
    return mesh;
  } catch (const Error& e) {
    return reject(std::string("inconsistent contents: ") + e.what());
  }
}

LightMeshLoad load_or_build_light_mesh(const Scene& scene, const Lattice& lattice,
                                       const LatticeValueSource& source, const std::string& path,
                                       const ProgressSink& progress, LightMeshShare* share) {
  const auto build = [&] {
    LightMeshData d = LightMesh::find_points(scene, lattice, nullptr, progress, share);
    compute_light_mesh_values(d, source, nullptr, progress, share);
    return LightMesh(std::move(d));
  };
  if (path.empty()) return {build(), false, "", ""};
  const uint64_t key = light_mesh_key(scene, lattice, source.mode());
  std::string why;
  const LightMeshCacheExpectation expect = light_mesh_cache_expectation(scene, lattice, source);
  std::optional<LightMesh> cached = read_light_mesh_cache(path, key, &why, &expect);
  // Sharing processes all read the cache or all compute: the computation needs every one.
  const bool everyone_read = share ? share->all(cached.has_value()) : cached.has_value();
  if (everyone_read) return {std::move(*cached), true, "", ""};
  if (cached) why = "another process could not read it";
  cached.reset();
  LightMeshLoad load{build(), false, why, ""};
  if (share && !share->writes_shared_files()) return load;
  try {
    write_light_mesh_cache(path, load.mesh, key);
  } catch (const IoError& e) {
    load.write_error = e.what();
  }
  return load;
}

}  // namespace lmm
