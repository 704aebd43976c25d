#pragma once
// The closest hits of one pass's Whitted trees, kept tile by tile for a second pass over the
// same trees. The trees do not depend on the lighting, so LMM's view pass (which only notes what
// Psi will read) and its render walk the same rays: the render reads each hit back instead of
// tracing it again, and gets the very hits, so the image is the same.
//
// Use:
//   HitTape tape(tile_count, byte_limit);
//   options.record_hits = &tape;   render_tiles(...)   // the first pass
//   options.replay_hits = &tape;   render_tiles(...)   // the second: kept tiles read back
//
// A tile is kept only whole: a hit an entry cannot hold exactly, or a tape past its byte limit,
// leaves the tile out and the second pass traces it.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/image.h"
#include "core/scene.h"

namespace lmm {

class HitTape {
 public:
  // Tiles are numbered by their index into image_tiles() of the whole image.
  HitTape(size_t tile_count, size_t byte_limit);
  ~HitTape();
  HitTape(const HitTape&) = delete;
  HitTape& operator=(const HitTape&) = delete;

  // A hit in 24 bytes: Embree's barycentrics are floats (its distances too, but a sphere's is
  // refined in double), and the shape's kind, or a miss, takes the index's top two bits. No
  // default values, so that the tape's pages are touched only where written.
  struct Entry {
    double t;
    float u, v;
    uint32_t shape_and_kind, primitive;
  };

  // One tile's hits in the order a pass asks for them.
  class Track {
   public:
    bool replaying() const { return replay_ != nullptr; }
    // Recording: notes the hit (or spoils the track where an entry cannot hold it exactly).
    void record(const SurfaceHit& hit);
    // Replaying: the next hit, in the order they were recorded.
    SurfaceHit next();

   private:
    friend class HitTape;
    std::vector<Entry>* scratch_ = nullptr;  // recording: the thread's, reused tile after tile
    const Entry* replay_ = nullptr;
    size_t count_ = 0, next_ = 0;
    bool spoiled_ = false;
  };

  // A track recording into this thread's scratch (emptied); keep() then copies it into the tape
  // unless it is spoiled or would take the tape past its byte limit. keep() from any thread,
  // each tile once.
  Track start_recording() const;
  void keep(size_t tile, const PixelRect& rect, const Track& track);
  // Points `track` at tile `tile`'s hits when they were kept for exactly `rect`; false where
  // they were not (trace the tile).
  bool replay(size_t tile, const PixelRect& rect, Track& track) const;

  size_t kept_tiles() const;
  size_t bytes() const { return used_.load(std::memory_order_relaxed) * sizeof(Entry); }

 private:
  struct Tile {
    PixelRect rect;
    size_t first = 0, count = 0;
    bool kept = false;
  };
  std::vector<Tile> tiles_;
  // The entries of every kept tile, in one mapping of the byte limit (in huge pages where the
  // system grants them: the tape is written once, and a page fault per 4 kB cost the view pass
  // more than the tracing it saves); only the pages written become resident.
  Entry* entries_ = nullptr;
  size_t capacity_ = 0;
  std::atomic<size_t> used_{0};
};

}  // namespace lmm
