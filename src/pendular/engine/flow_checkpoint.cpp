// Checkpoints of the many-particle engine: everything that determines the next step (particles
// in slot order, forces included, the neighbour list with its history and reference positions,
// wall links with their liquid and the walls' film reservoirs) in a little-endian binary file, so
// that a restarted run continues bit for bit.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <optional>
#include <span>
#include <type_traits>

#include "pendular/core/atomic_file.hpp"
#include "pendular/core/checksum.hpp"
#include "pendular/core/error.hpp"
#include "pendular/core/input_file.hpp"
#include "pendular/core/pair_history.hpp"
#include "pendular/engine/flow_simulation.hpp"

namespace pendular {

namespace {

constexpr std::string_view magic = "PENDULAR-CHECKPOINT\n";
// 3: wall liquid links and reservoirs; 4: each pair's history packed in the layout of the model
// that wrote it, the layout's field names in the header; 5: format 4 followed by the XXH3-64 of
// every byte before it (formats 3 and 4 still load, unchecked).
constexpr std::uint32_t format_version = 7;
/// Format 7 keys a wall link by its particle and contact (a mesh's corner) and keeps its normal.
constexpr std::uint32_t multi_contact_version = 7;
/// Format 6 adds the liquid of removed walls and deleted particles (a run's stages).
constexpr std::uint32_t staged_version = 6;
/// From format 5 on, the file ends with the XXH3-64 of the rest.
constexpr std::uint32_t checksummed_version = 5;
constexpr std::uint32_t packed_history_version = 4;
constexpr std::uint32_t fixed_history_version = 3;
constexpr std::size_t checksum_size = sizeof(std::uint64_t);

/// The file's format: the version after the magic text, or 0 where there is none.
std::uint32_t format_of(std::string_view bytes) {
  const std::size_t at = sizeof(std::uint64_t) + magic.size();
  std::uint32_t version = 0;
  if (bytes.size() >= at + sizeof version) std::memcpy(&version, bytes.data() + at, sizeof version);
  return version;
}

/// True if every particle's values can be stepped: finite, a positive radius and mass, no
/// negative liquid, and ids (`sorted_ids`, the store's in increasing order) that are unique and
/// below the next id to give. A checkpoint of format 3 or 4 carries no checksum, so a changed
/// byte reaches these values unnoticed.
bool particles_are_sound(const ParticleStore& p, const std::vector<ParticleId>& sorted_ids) {
  const auto finite = [](double v) { return std::isfinite(v); };
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (!is_finite(p.position[k]) || !is_finite(p.velocity[k]) ||
        !is_finite(p.angular_velocity[k]) || !is_finite(p.force[k]) || !is_finite(p.torque[k]) ||
        !finite(p.radius[k]) || !(p.radius[k] > 0.0) || !finite(p.mass[k]) || !(p.mass[k] > 0.0) ||
        !finite(p.liquid_volume[k]) || p.liquid_volume[k] < 0.0 || p.id[k] >= p.next_id())
      return false;
  }
  return std::adjacent_find(sorted_ids.begin(), sorted_ids.end()) == sorted_ids.end();
}

/// The checkpoint's bytes without its checksum, once the checksum matches them.
std::string verified(std::string bytes, const std::string& name) {
  if (format_of(bytes) < checksummed_version) return bytes;
  std::uint64_t stored = 0;
  if (bytes.size() >= checksum_size) {
    std::memcpy(&stored, bytes.data() + bytes.size() - checksum_size, checksum_size);
    bytes.resize(bytes.size() - checksum_size);
  }
  if (bytes.empty() || xxh3_of(bytes) != stored) {
    throw InputError(fmt::format(
        "{}: error: checkpoint is damaged: its checksum does not match its contents (a changed "
        "or lost byte), so the run cannot continue from it; run again with --overwrite "
        "(from t = 0) in place of --restart",
        name));
  }
  return bytes;
}

}  // namespace

class CheckpointWriter {
 public:
  explicit CheckpointWriter(const ByteSink& sink) : sink_(sink) {}
  template <class T>
  void value(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    sink_(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void array(const std::vector<T>& v) {
    value(static_cast<std::uint64_t>(v.size()));
    if (!v.empty()) sink_(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  /// An array of `count` values, value_at(0), value_at(1), ... (called in that order), written
  /// in chunks: a derived array is never held whole (a checkpoint must not set a run's peak).
  template <class T, class ValueAt>
  void derived_array(std::size_t count, ValueAt&& value_at) {
    static_assert(std::is_trivially_copyable_v<T>);
    value(static_cast<std::uint64_t>(count));
    std::array<T, 1024> chunk{};
    for (std::size_t k = 0; k < count; k += chunk.size()) {
      const std::size_t m = std::min(chunk.size(), count - k);
      for (std::size_t q = 0; q < m; ++q) chunk[q] = value_at(k + q);
      sink_(reinterpret_cast<const char*>(chunk.data()), m * sizeof(T));
    }
  }
  void text(std::string_view s) {
    value(static_cast<std::uint64_t>(s.size()));
    sink_(s.data(), s.size());
  }
  /// A pair's history: the packed fields of the model's layout (core/pair_history.hpp).
  void state(const HistoryLayout& layout, const PairState& s) {
    std::array<std::byte, 64> packed{};
    const std::size_t size = layout.packed_size();
    pack_history(layout, s, std::span<std::byte>(packed.data(), size));
    sink_(reinterpret_cast<const char*>(packed.data()), size);
  }

 private:
  const ByteSink& sink_;
};

namespace {

class Reader {
 public:
  Reader(std::string bytes, std::string file) : in_(std::move(bytes)), file_(std::move(file)) {}
  template <class T>
  T value() {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T));
    T v;
    std::memcpy(&v, in_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  template <class T>
  std::vector<T> array() {
    const auto count = value<std::uint64_t>();
    if (count > (in_.size() - at_) / sizeof(T)) corrupt();
    std::vector<T> v(count);
    if (count > 0) std::memcpy(v.data(), in_.data() + at_, count * sizeof(T));
    at_ += count * sizeof(T);
    return v;
  }
  std::string text() {
    const auto count = value<std::uint64_t>();
    need(count);
    std::string s = in_.substr(at_, count);
    at_ += count;
    return s;
  }
  /// A pair's history in the file's layout; format 3 wrote every field of a fixed record.
  PairState state(std::uint32_t version, const HistoryLayout& layout) {
    if (version == fixed_history_version) return fixed_record_state();  // else 4 and 5
    const std::size_t size = layout.packed_size();
    need(size);
    const PairState s = unpack_history(
        layout,
        std::span<const std::byte>(reinterpret_cast<const std::byte*>(in_.data() + at_), size));
    at_ += size;
    return s;
  }
  PairState fixed_record_state() {
    PairState s;
    for (bool* b : {&s.active, &s.in_contact, &s.ever_touched, &s.bridge_formed, &s.rebounded,
                    &s.has_previous_margin})
      *b = value<std::uint8_t>() != 0;
    s.bridge_volume = value<double>();
    const auto model_slot = value<double>();
    std::memcpy(&s.capillary_overlap_term, &model_slot, sizeof model_slot);
    s.tangential_spring = value<Vec3>();
    return s;
  }
  [[noreturn]] void corrupt() const {
    throw InputError(fmt::format("{}: error: checkpoint is truncated or corrupt", file_));
  }
  [[nodiscard]] bool at_end() const noexcept { return at_ == in_.size(); }
  [[nodiscard]] std::string_view peek(std::size_t count) const {
    return std::string_view{in_}.substr(at_, count);
  }
  void skip(std::size_t count) {
    need(count);
    at_ += count;
  }

 private:
  void need(std::size_t count) const {
    if (count > in_.size() - at_) corrupt();
  }
  std::string in_;
  std::string file_;
  std::size_t at_ = 0;
};

}  // namespace

void FlowSimulation::save_checkpoint(const std::filesystem::path& file,
                                     const std::string& tag) const {
  // A decomposed run's root writes the whole run's state; the others only send theirs.
  std::optional<WholeState> whole;
  if (decomposition_ != nullptr) {
    whole = gather_whole_state();
    if (!decomposition_->group->is_root()) return;
  }
  write_file_atomically(file, [&](const ByteSink& sink) {
    StreamingChecksum checksum;
    const ByteSink summed = [&](const char* data, std::size_t size) {
      checksum.add(data, size);
      sink(data, size);
    };
    if (decomposition_ != nullptr) {
      write_checkpoint(
          CheckpointWriter(summed), tag,
          {whole->particles, whole->list, whole->wall_states, whole->wall_film_taken,
           whole->retired_wall_film_taken, whole->removed_liquid, whole->dropped_states});
    } else {
      write_checkpoint(CheckpointWriter(summed), tag,
                       {particles_, list_, wall_states_, wall_film_taken_, retired_wall_film_taken_,
                        removed_liquid_, dropped_states_});
    }
    const std::uint64_t value = checksum.value();
    sink(reinterpret_cast<const char*>(&value), sizeof value);
  });
}

void FlowSimulation::write_checkpoint(CheckpointWriter&& w, const std::string& tag,
                                      const CheckpointContent& c) const {
  const HistoryLayout layout = history_layout();
  w.text(magic);
  w.value(format_version);
  w.text(layout.names());
  w.text(tag);
  w.value(time_);
  w.value(step_count_);
  w.value(static_cast<std::uint64_t>(c.particles.next_id()));
  const ParticleStore& p = c.particles;
  w.array(p.id);
  w.array(p.position);
  w.array(p.velocity);
  w.array(p.angular_velocity);
  w.array(p.force);
  w.array(p.torque);
  w.array(p.radius);
  w.array(p.mass);
  // The store derives 1/m; format 3 keeps the array, so that files stay readable both ways.
  w.derived_array<double>(p.size(), [&](std::size_t k) { return p.inverse_mass(k); });
  w.array(p.liquid_volume);
  w.array(p.material);
  const VerletList::Snapshot& list = c.list.snapshot();
  // Format 3 holds each pair's lower slot (the list keeps where each slot's pairs start).
  std::uint32_t lower = 0;
  const std::size_t pairs = list.pair_code.size();
  w.derived_array<std::uint32_t>(pairs, [&](std::size_t k) {
    return lower = advance_lower_slot(list.first_pair.data(), lower, k);
  });
  // and each pair's higher slot and image shift apart (the list packs them into one word).
  w.derived_array<std::uint32_t>(pairs, [&](std::size_t k) { return c.list.second(k); });
  w.derived_array<std::uint8_t>(pairs, [&](std::size_t k) {
    return static_cast<std::uint8_t>(list.pair_code[k] >> pair_slot_bits);
  });
  w.value(static_cast<std::uint64_t>(list.state_flags.size()));
  for (std::size_t k = 0; k < list.state_flags.size(); ++k) w.state(layout, c.list.state(k));
  w.array(list.position_at_build);
  w.value(list.build_origin);
  for (const Vec3& s : list.shifts) w.value(s);
  w.value(list.skin);
  w.value(list.build_count);
  w.value(reach_);
  w.value(c.dropped_states);
  w.value(static_cast<std::uint64_t>(c.wall_states.size()));
  for (const auto& states : c.wall_states) {
    // In id order, by reference: a copy of the states would be a run's peak (a bed's floor
    // holds a link per bottom particle).
    std::vector<const std::pair<const WallLinkKey, WallContactState>*> sorted;
    sorted.reserve(states.size());
    for (const auto& link : states) sorted.push_back(&link);
    std::sort(sorted.begin(), sorted.end(),
              [](const auto* a, const auto* b) { return a->first < b->first; });
    w.value(static_cast<std::uint64_t>(sorted.size()));
    for (const auto* link : sorted) {
      const auto& [key, s] = *link;
      w.value(key.id);
      w.value(key.contact);
      w.value(s.normal);
      w.value(s.tangential_spring);
      w.value(s.last_step);
      w.value(static_cast<std::uint8_t>(s.in_contact));
      w.state(layout, s.liquid.pair);
      w.value(s.liquid.particle_share);
    }
  }
  w.array(c.wall_film_taken);
  w.value(c.retired_wall_film_taken);
  w.value(c.removed_liquid);
  w.text(magic);
}

std::uint64_t FlowSimulation::checkpoint_step(const std::filesystem::path& file) {
  const std::string name = file.string();
  Reader r(verified(read_input_file(file, "the checkpoint", half_physical_memory()), name), name);
  if (r.text() != magic)
    throw InputError(fmt::format("{}: error: not a pendular checkpoint", name));
  const auto version = r.value<std::uint32_t>();
  if (version < fixed_history_version || version > format_version) {
    throw InputError(
        fmt::format("{}: error: checkpoint format {} is not supported (this build "
                    "reads formats {} to {})",
                    name, version, fixed_history_version, format_version));
  }
  if (version >= packed_history_version) (void)r.text();  // the pair history's layout
  (void)r.text();                                         // the tag
  (void)r.value<double>();                                // the time
  return r.value<std::uint64_t>();
}

std::string FlowSimulation::load_checkpoint(const std::filesystem::path& file) {
  const std::string name = file.string();
  Reader r(verified(read_input_file(file, "the checkpoint", half_physical_memory()), name), name);
  if (r.text() != magic) {
    throw InputError(fmt::format("{}: error: not a pendular checkpoint", name));
  }
  const auto version = r.value<std::uint32_t>();
  if (version < fixed_history_version || version > format_version) {
    throw InputError(
        fmt::format("{}: error: checkpoint format {} is not supported (this build "
                    "reads formats {} to {})",
                    name, version, fixed_history_version, format_version));
  }
  HistoryLayout layout = history_layout();  // then the file's: how its pairs are packed
  if (version >= packed_history_version) {
    const std::string written = r.text();
    std::string unknown;
    const std::optional<HistoryLayout> file_layout = HistoryLayout::parse(written, unknown);
    if (!file_layout) {
      throw InputError(fmt::format(
          "{}: error: checkpoint's pair history has a field this build does not know: \"{}\"", name,
          unknown));
    }
    // A field the model does not keep would be dropped (a bridge's liquid lost, a rebound
    // forgotten); one it keeps that the file lacks starts empty (liquid added to a dry bed).
    if (!layout.packed().contains(*file_layout)) {
      throw InputError(fmt::format(
          "{}: error: checkpoint's pair history holds [{}], but the model keeps only [{}]: "
          "restart with the model (and parts) that wrote it",
          name, written, layout.names()));
    }
    layout = *file_layout;
  }
  std::string tag = r.text();
  const auto time = r.value<double>();
  const auto steps = r.value<std::uint64_t>();
  const auto next_id = r.value<std::uint64_t>();
  ParticleStore p;
  p.id = r.array<ParticleId>();
  p.position = r.array<Vec3>();
  p.velocity = r.array<Vec3>();
  p.angular_velocity = r.array<Vec3>();
  p.force = r.array<Vec3>();
  p.torque = r.array<Vec3>();
  p.radius = r.array<double>();
  p.mass = r.array<double>();
  const std::vector<double> inverse_mass = r.array<double>();
  p.liquid_volume = r.array<double>();
  p.material = r.array<MaterialIndex>();
  p.set_next_id(next_id);
  const std::size_t n = p.id.size();
  for (const std::size_t size : {p.position.size(), p.velocity.size(), p.angular_velocity.size(),
                                 p.force.size(), p.torque.size(), p.radius.size(), p.mass.size(),
                                 inverse_mass.size(), p.liquid_volume.size(), p.material.size()})
    if (size != n) r.corrupt();
  for (std::size_t k = 0; k < n; ++k)
    if (!(inverse_mass[k] == p.inverse_mass(k))) r.corrupt();  // written as 1 / mass
  for (const MaterialIndex m : p.material)
    if (m >= materials_.material_count()) r.corrupt();
  std::vector<ParticleId> ids = p.id;
  std::sort(ids.begin(), ids.end());
  if (!particles_are_sound(p, ids)) r.corrupt();
  VerletList::Snapshot list;
  const std::vector<std::uint32_t> pair_i = r.array<std::uint32_t>();
  const std::vector<std::uint32_t> pair_j = r.array<std::uint32_t>();
  const std::vector<std::uint8_t> pair_shift = r.array<std::uint8_t>();
  const auto state_count = r.value<std::uint64_t>();
  if (state_count != pair_i.size() || pair_j.size() != state_count ||
      pair_shift.size() != state_count || n > max_list_particles)
    r.corrupt();
  list.state_values.reserve(state_count);
  list.state_flags.reserve(state_count);
  for (std::uint64_t k = 0; k < state_count; ++k) {
    const PairState s = r.state(version, layout);
    list.state_values.push_back(s);
    list.state_flags.push_back(pack_flags(s));
  }
  // The pair loop relies on the build's order: firsts increasing, each below its second.
  for (std::size_t k = 0; k < state_count; ++k)
    if (pair_i[k] >= n || pair_j[k] >= n || pair_shift[k] >= 27 || pair_i[k] >= pair_j[k] ||
        (k > 0 && pair_i[k] < pair_i[k - 1]))
      r.corrupt();
  list.pair_code.resize(state_count);
  for (std::size_t k = 0; k < state_count; ++k)
    list.pair_code[k] = pair_j[k] | std::uint32_t{pair_shift[k]} << pair_slot_bits;
  list.first_pair.assign(n + 1, 0);
  for (const std::uint32_t i : pair_i) ++list.first_pair[i + 1];
  for (std::size_t i = 0; i < n; ++i) list.first_pair[i + 1] += list.first_pair[i];
  list.position_at_build = r.array<std::array<float, 3>>();
  for (const auto& x : list.position_at_build)
    if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2])) r.corrupt();
  list.build_origin = r.value<Vec3>();
  for (Vec3& s : list.shifts) s = r.value<Vec3>();
  list.skin = r.value<double>();
  list.build_count = r.value<std::uint64_t>();
  const auto reach = r.value<double>();
  const auto dropped = r.value<std::uint64_t>();
  if (r.value<std::uint64_t>() != walls_.size()) {
    throw InputError(
        fmt::format("{}: error: checkpoint has a different number of walls than the "
                    "scenario ({}); restart with the scenario that wrote it",
                    name, walls_.size()));
  }
  std::vector<WallLinkTable> walls(walls_.size());
  for (auto& states : walls) {
    const auto count = r.value<std::uint64_t>();
    for (std::uint64_t k = 0; k < count; ++k) {
      WallLinkKey key{r.value<ParticleId>(), 0};
      WallContactState s;
      if (version >= multi_contact_version) {
        key.contact = r.value<std::uint32_t>();
        s.normal = r.value<Vec3>();
        if (key.contact >= 2 * max_mesh_contacts || !std::isfinite(norm(s.normal))) r.corrupt();
      }
      s.tangential_spring = r.value<Vec3>();
      s.last_step = r.value<std::uint64_t>();
      s.in_contact = r.value<std::uint8_t>() != 0;
      s.liquid.pair = r.state(version, layout);
      s.liquid.particle_share = r.value<double>();
      // A link names a particle of the file, once.
      if (!std::binary_search(ids.begin(), ids.end(), key.id) || !states.insert(key, s))
        r.corrupt();
    }
  }
  std::vector<double> wall_film_taken = r.array<double>();
  if (wall_film_taken.size() != walls_.size()) r.corrupt();
  double retired_wall_film_taken = 0.0;
  double removed_liquid = 0.0;
  if (version >= staged_version) {
    retired_wall_film_taken = r.value<double>();
    removed_liquid = r.value<double>();
    if (!std::isfinite(retired_wall_film_taken) || !std::isfinite(removed_liquid) ||
        removed_liquid < 0.0)
      r.corrupt();
  }
  if (r.text() != magic || !r.at_end()) r.corrupt();

  time_ = time;
  step_count_ = steps;
  place_walls();  // where the walls are at the checkpoint's time
  if (decomposition_ != nullptr) {
    // Whatever process count wrote it: each process takes its region's part.
    WholeState whole{std::move(p),
                     {},
                     std::move(walls),
                     std::move(wall_film_taken),
                     retired_wall_film_taken,
                     removed_liquid,
                     dropped};
    whole.list.restore(std::move(list));
    distribute_whole_state(std::move(whole));
    return tag;
  }
  particles_ = std::move(p);
  velocity_estimate_.resize(n);  // recomputed at the start of the next step
  angular_velocity_estimate_.resize(n);
  list_.restore(std::move(list));
  wall_states_ = std::move(walls);
  wall_film_taken_ = std::move(wall_film_taken);
  retired_wall_film_taken_ = retired_wall_film_taken;
  removed_liquid_ = removed_liquid;
  reach_ = reach;
  dropped_states_ = dropped;
  return tag;
}

}  // namespace pendular
