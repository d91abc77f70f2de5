#pragma once
// The links of particles with one wall: solid contacts, bridges, film overlaps, each with its
// history. A plane or a cylinder meets a particle once; a mesh meets it once per face of a sharp
// internal corner it touches (walls/wall.hpp, max_mesh_contacts), so a link is keyed by the
// particle and which of its contacts with the wall it is.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <unordered_map>

#include "pendular/core/particle_store.hpp"
#include "pendular/core/vec3.hpp"
#include "pendular/liquid/wall_liquid.hpp"

namespace pendular {

/// History of one particle's link with one wall: solid contact, bridge or film overlap.
struct WallContactState {
  Vec3 tangential_spring;       ///< m
  std::uint64_t last_step = 0;  ///< step of the last evaluation that kept the link
  bool in_contact = false;      ///< solids overlapped at the last evaluation
  WallLiquidState liquid;       ///< the wet model's bridge or film history
  /// Unit, from the centre towards the wall at the last evaluation: a mesh's contacts in the
  /// next step are matched to its links by it. Zero where unknown (a link read from a checkpoint
  /// of a format without it): such a link takes the particle's nearest contact.
  Vec3 normal;
};

/// Which link: the particle, and which of its contacts with the wall (0 unless a mesh touches
/// it at several faces). The contact index only names the link; it says nothing of its order.
struct WallLinkKey {
  ParticleId id = 0;
  std::uint32_t contact = 0;
  friend constexpr bool operator==(const WallLinkKey&, const WallLinkKey&) = default;
  /// By particle, then contact: the order outputs and sums take links in.
  friend constexpr bool operator<(const WallLinkKey& a, const WallLinkKey& b) {
    return a.id != b.id ? a.id < b.id : a.contact < b.contact;
  }
};

struct WallLinkKeyHash {
  std::size_t operator()(const WallLinkKey& k) const noexcept {
    // Contact 0 hashes as the id alone: the links of a plane keep the order they always had.
    return std::hash<ParticleId>{}(k.id) ^ (std::size_t{k.contact} * 0x9e3779b97f4a7c15ULL);
  }
};

/// A wall's links, with an index of the particles holding more than one, so that the common
/// particle (one contact) costs one lookup.
class WallLinkTable {
 public:
  using Map = std::unordered_map<WallLinkKey, WallContactState, WallLinkKeyHash>;

  [[nodiscard]] WallContactState* find(const WallLinkKey& key) noexcept {
    const auto it = links_.find(key);
    return it == links_.end() ? nullptr : &it->second;
  }
  [[nodiscard]] const WallContactState* find(const WallLinkKey& key) const noexcept {
    const auto it = links_.find(key);
    return it == links_.end() ? nullptr : &it->second;
  }
  /// False (and nothing changes) where the link exists.
  bool insert(const WallLinkKey& key, const WallContactState& state) {
    if (!links_.emplace(key, state).second) return false;
    if (key.contact != 0) ++extra_links_[key.id];
    return true;
  }
  /// The particle may hold links other than contact 0.
  [[nodiscard]] bool has_extra_links(ParticleId id) const noexcept {
    return !extra_links_.empty() && extra_links_.contains(id);
  }
  /// Erases every link for which pred(key, state) holds.
  template <class Pred>
  void erase_if(Pred pred) {
    for (auto it = links_.begin(); it != links_.end();) {
      if (!pred(it->first, it->second)) {
        ++it;
        continue;
      }
      if (it->first.contact != 0) {
        const auto extra = extra_links_.find(it->first.id);
        if (--extra->second == 0) extra_links_.erase(extra);
      }
      it = links_.erase(it);
    }
  }
  void clear() noexcept {
    links_.clear();
    extra_links_.clear();
  }
  [[nodiscard]] std::size_t size() const noexcept { return links_.size(); }
  [[nodiscard]] bool empty() const noexcept { return links_.empty(); }
  [[nodiscard]] Map::const_iterator begin() const noexcept { return links_.begin(); }
  [[nodiscard]] Map::const_iterator end() const noexcept { return links_.end(); }

 private:
  Map links_;
  std::unordered_map<ParticleId, std::uint32_t> extra_links_;  ///< links with contact != 0
};

}  // namespace pendular
