#include "core/image_merge.h"

#include <fmt/format.h>

#include "core/error.h"

namespace lmm {
namespace {

struct Part {
  std::filesystem::path path;
  ImageWindow window;
  Image image;
  ImageMetadata metadata;
};

std::string rect_text(const PixelRect& r) {
  return fmt::format("[{}, {}) x [{}, {})", r.x0, r.x1, r.y0, r.y1);
}

std::string planes_of(const Image& image) {
  std::string text = "R, G, B";
  for (const ImagePlane& p : image.planes())
    for (const std::string& c : p.channel_names())
      text += ", " + (p.name() == kAlphaPlane ? std::string("A") : p.name() + "." + c);
  return text;
}

}  // namespace

MergedImage merge_crops(const std::vector<std::filesystem::path>& paths) {
  if (paths.empty()) throw Error("lmm merge needs at least one part");
  std::vector<Part> parts;
  for (const std::filesystem::path& path : paths) {
    Part p;
    p.path = path;
    p.window = read_exr_window(path);
    p.image = read_exr(path, &p.metadata);
    parts.push_back(std::move(p));
  }
  const Part& first = parts.front();
  const int width = first.window.full_width, height = first.window.full_height;
  const std::optional<std::string> hash = first.metadata.get_string("scene_hash");
  for (const Part& p : parts) {
    const std::string name = p.path.string();
    if (p.window.full_width != width || p.window.full_height != height)
      throw Error(fmt::format("{} is a crop of a {}x{} image, {} of a {}x{} one: not parts of "
                              "one render",
                              name, p.window.full_width, p.window.full_height,
                              first.path.string(), width, height));
    if (p.metadata.get_string("scene_hash") != hash)
      throw Error(fmt::format("{} has scene hash {}, {} has {}: parts of different scenes or "
                              "settings",
                              name, p.metadata.get_string("scene_hash").value_or("none"),
                              first.path.string(), hash.value_or("none")));
    if (planes_of(p.image) != planes_of(first.image))
      throw Error(fmt::format("{} holds the channels {}, {} holds {}", name, planes_of(p.image),
                              first.path.string(), planes_of(first.image)));
  }
  // Which part covers each pixel: a second claim is an overlap, no claim a gap.
  std::vector<int> owner(size_t(width) * height, -1);
  for (size_t i = 0; i < parts.size(); ++i) {
    const PixelRect& r = parts[i].window.data;
    for (int y = r.y0; y < r.y1; ++y)
      for (int x = r.x0; x < r.x1; ++x) {
        int& o = owner[size_t(y) * width + x];
        if (o >= 0)
          throw Error(fmt::format("{} {} and {} {} overlap (pixel {}, {} is in both)",
                                  parts[size_t(o)].path.string(), rect_text(parts[size_t(o)].window.data),
                                  parts[i].path.string(), rect_text(r), x, y));
        o = int(i);
      }
  }
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      if (owner[size_t(y) * width + x] < 0)
        throw Error(fmt::format("the parts leave pixel {}, {} of the {}x{} image uncovered (a "
                                "missing crop)",
                                x, y, width, height));

  MergedImage merged;
  merged.image = Image(width, height);
  for (const ImagePlane& p : first.image.planes())
    merged.image.add_plane(p.name(), p.channels(), p.channel_names());
  for (const Part& part : parts) {
    const PixelRect& r = part.window.data;
    for (int y = r.y0; y < r.y1; ++y)
      for (int x = r.x0; x < r.x1; ++x) {
        merged.image.set_rgb(x, y, part.image.rgb(x - r.x0, y - r.y0));
        for (const ImagePlane& source : part.image.planes()) {
          ImagePlane& target = merged.image.plane(source.name());
          for (int c = 0; c < source.channels(); ++c)
            target.at(x, y, c) = source.at(x - r.x0, y - r.y0, c);
        }
      }
  }
  // The render's description is the first part's (the parts share their scene hash); its timings
  // and counters are that part's alone.
  merged.metadata = first.metadata;
  merged.metadata.erase("crop");
  merged.metadata.set("merged_parts", int64_t(parts.size()));
  return merged;
}

}  // namespace lmm
