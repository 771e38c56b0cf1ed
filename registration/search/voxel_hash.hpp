#pragma once
// An open-addressing hash table from integer voxel coordinates to a dense index 0..size()-1.
// Shared by voxel-grid downsampling, the NDT cell map and the voxel neighbour map. Keys are three
// int32 (no bit packing), so voxel indices of UTM-scale coordinates (5.4e6 m / 0.1 m = 5.4e7) fit.
// Linear probing on a power-of-two table kept at most half full; no allocation per lookup.

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <vector>

namespace georeg::registration {

struct VoxelKey {
  std::int32_t x, y, z;
  bool operator==(const VoxelKey& o) const { return x == o.x && y == o.y && z == o.z; }
};

inline VoxelKey voxel_key(const Eigen::Vector3d& p, double inv_voxel) {
  return {static_cast<std::int32_t>(std::floor(p.x() * inv_voxel)),
          static_cast<std::int32_t>(std::floor(p.y() * inv_voxel)),
          static_cast<std::int32_t>(std::floor(p.z() * inv_voxel))};
}

class VoxelHash {
 public:
  static constexpr std::uint32_t kNone = 0xffffffffu;

  /// `expected` voxels can be inserted before the table grows.
  explicit VoxelHash(std::size_t expected = 1024) { reset(expected); }

  void reset(std::size_t expected) {
    std::size_t cap = 16;
    while (cap < 2 * expected) cap <<= 1;
    slots_.assign(cap, Slot{{0, 0, 0}, kNone});
    mask_ = cap - 1;
    size_ = 0;
  }

  std::size_t size() const { return size_; }

  /// Index of `key`, inserting it with the next dense index if new. `inserted` tells which.
  std::uint32_t insert(const VoxelKey& key, bool& inserted) {
    if (2 * (size_ + 1) > slots_.size()) grow();
    std::size_t i = hash(key) & mask_;
    while (slots_[i].value != kNone) {
      if (slots_[i].key == key) {
        inserted = false;
        return slots_[i].value;
      }
      i = (i + 1) & mask_;
    }
    slots_[i] = Slot{key, static_cast<std::uint32_t>(size_)};
    inserted = true;
    return static_cast<std::uint32_t>(size_++);
  }

  /// Index of `key`, or kNone.
  std::uint32_t find(const VoxelKey& key) const {
    std::size_t i = hash(key) & mask_;
    while (slots_[i].value != kNone) {
      if (slots_[i].key == key) return slots_[i].value;
      i = (i + 1) & mask_;
    }
    return kNone;
  }

 private:
  struct Slot {
    VoxelKey key;
    std::uint32_t value;
  };

  static std::size_t hash(const VoxelKey& k) {
    // Combine the three coordinates, then the splitmix64 finaliser (Steele et al. 2014) so that
    // every input bit reaches the low bits the mask keeps.
    std::uint64_t h = static_cast<std::uint32_t>(k.x);
    h = h * 0x9E3779B97F4A7C15ull + static_cast<std::uint32_t>(k.y);
    h = h * 0x9E3779B97F4A7C15ull + static_cast<std::uint32_t>(k.z);
    h ^= h >> 30;
    h *= 0xBF58476D1CE4E5B9ull;
    h ^= h >> 27;
    h *= 0x94D049BB133111EBull;
    h ^= h >> 31;
    return static_cast<std::size_t>(h);
  }

  void grow() {
    std::vector<Slot> old;
    old.swap(slots_);
    slots_.assign(old.size() * 2, Slot{{0, 0, 0}, kNone});
    mask_ = slots_.size() - 1;
    for (const Slot& s : old) {
      if (s.value == kNone) continue;
      std::size_t i = hash(s.key) & mask_;
      while (slots_[i].value != kNone) i = (i + 1) & mask_;
      slots_[i] = s;
    }
  }

  std::vector<Slot> slots_;
  std::size_t mask_ = 0;
  std::size_t size_ = 0;
};

}  // namespace georeg::registration
