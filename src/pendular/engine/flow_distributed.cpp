// The many-particle engine on a domain cut into one region per process (engine/halo.hpp,
// core/spatial_partition.hpp). Each process integrates its own particles; a pair between two
// processes is evaluated once, by the owner of its lower id, which sends the force, torque, film
// change and rebound jump on the other particle back to its owner (as LAMMPS does with
// `newton on`). A pair's history lives with the owner of its lower id, and moves with that
// particle; a wall link lives with its particle. See docs/decisions.md, "One domain over several
// processes".
#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstring>
#include <limits>
#include <numeric>
#include <span>
#include <stdexcept>
#include <tuple>
#include <type_traits>
#include <unordered_map>
#include <utility>

#include "pendular/core/byte_packing.hpp"
#include "pendular/core/error.hpp"
#include "pendular/core/permutation.hpp"
#include "pendular/engine/flow_simulation.hpp"

namespace pendular {

namespace {

static_assert(std::is_trivially_copyable_v<WallContactState>);
static_assert(std::is_trivially_copyable_v<VerletList::IdHistory>);

/// Adds the wall-clock time of its scope to `seconds`.
class ScopeTimer {
 public:
  explicit ScopeTimer(double& seconds) : seconds_(seconds) {}
  ~ScopeTimer() {
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  ScopeTimer(const ScopeTimer&) = delete;
  ScopeTimer& operator=(const ScopeTimer&) = delete;

 private:
  double& seconds_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

/// A particle as it moves to another process, or as its owner first sends it as a ghost (image
/// shift applied): the store's fields and the predicted velocities.
struct MovingParticle {
  ParticleId id = 0;
  Vec3 position;
  Vec3 velocity;
  Vec3 angular_velocity;
  Vec3 force;
  Vec3 torque;
  Vec3 velocity_estimate;
  Vec3 angular_velocity_estimate;
  double radius = 0.0;
  double mass = 0.0;
  double liquid_volume = 0.0;
  MaterialIndex material = 0;
};

/// The fields of the per-step ghost messages beyond the motion (an update: position and
/// predicted velocities) and the forces (a return: force and torque): the films where the model
/// is wet, the rebound jumps where it has a gap rebound. Fixed by the model's parts, so both
/// ends of a message know its layout; a dry bed's ghosts carry 120 B a step instead of 184.
struct GhostFields {
  bool liquid = true;
  bool jumps = true;
  [[nodiscard]] std::size_t update_size() const noexcept {
    return 3 * sizeof(Vec3) + (liquid ? sizeof(double) : 0);
  }
  [[nodiscard]] std::size_t return_size() const noexcept {
    return 2 * sizeof(Vec3) + (jumps ? 2 * sizeof(Vec3) : 0) + (liquid ? sizeof(double) : 0);
  }
};

GhostFields ghost_fields(bool wet, const AnyPairModel& model) {
  const bool jumps = std::visit(
      [](const auto& m) {
        if constexpr (requires { m.traits(); }) {
          return m.traits().gap_rebound;
        } else {
          return false;
        }
      },
      model);
  return {wet, jumps};
}

/// Writes the fields of a message's records one after the other into its buffer, which is
/// sized for them already: copies, no appends (the messages hold thousands of records).
class RecordWriter {
 public:
  explicit RecordWriter(std::string& out) noexcept : at_(out.data()) {}
  template <class T>
  void put(const T& value) noexcept {
    static_assert(std::is_trivially_copyable_v<T>);
    std::memcpy(at_, &value, sizeof(T));
    at_ += sizeof(T);
  }

 private:
  char* at_;
};

/// Reads the fields RecordWriter wrote; std::out_of_range past the message's end.
class RecordReader {
 public:
  explicit RecordReader(const std::string& in) noexcept
      : at_(in.data()), end_(in.data() + in.size()) {}
  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    if (static_cast<std::size_t>(end_ - at_) < sizeof(T))
      throw std::out_of_range("message ends before its records");
    T value;
    std::memcpy(&value, at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }

 private:
  const char* at_;
  const char* end_;
};

/// A wall link moving with its particle.
struct MovingWallLink {
  std::uint64_t wall = 0;
  WallLinkKey key;
  WallContactState state;
};

template <class T>
void pack_all(std::string& out, const std::vector<T>& items) {
  pack_value(out, static_cast<std::uint64_t>(items.size()));
  out.append(reinterpret_cast<const char*>(items.data()), items.size() * sizeof(T));
}

template <class T>
std::vector<T> unpack_all(ByteReader& in) {
  std::vector<T> items(in.value<std::uint64_t>());
  for (T& item : items) item = in.value<T>();
  return items;
}

/// One process's part of the whole run, as gather_whole_state collects it and
/// shares_of_processes deals it out.
struct ProcessPart {
  std::vector<MovingParticle> particles;
  std::vector<VerletList::IdHistory> histories;  ///< where the process's particle has the lower id
  std::vector<MovingWallLink> links;
  /// Each wall's film taken, then the retired walls', the removed liquid and the dropped
  /// histories: the process's shares of the run's sums.
  std::vector<double> sums;
};

std::string packed(const ProcessPart& part) {
  std::string message;
  pack_all(message, part.particles);
  pack_all(message, part.histories);
  pack_all(message, part.links);
  pack_all(message, part.sums);
  return message;
}

ProcessPart unpacked(ByteReader& in) {
  ProcessPart part;
  part.particles = unpack_all<MovingParticle>(in);
  part.histories = unpack_all<VerletList::IdHistory>(in);
  part.links = unpack_all<MovingWallLink>(in);
  part.sums = unpack_all<double>(in);
  return part;
}

void append_particle(ParticleStore& p, const MovingParticle& m) {
  p.id.push_back(m.id);
  p.position.push_back(m.position);
  p.velocity.push_back(m.velocity);
  p.angular_velocity.push_back(m.angular_velocity);
  p.force.push_back(m.force);
  p.torque.push_back(m.torque);
  p.radius.push_back(m.radius);
  p.mass.push_back(m.mass);
  p.liquid_volume.push_back(m.liquid_volume);
  p.material.push_back(m.material);
}

/// Slot k of `p` with its predicted velocities, as it travels.
MovingParticle moving_particle(const ParticleStore& p, const std::vector<Vec3>& velocity_estimate,
                               const std::vector<Vec3>& angular_velocity_estimate, std::size_t k) {
  return {p.id[k],     p.position[k], p.velocity[k],        p.angular_velocity[k],
          p.force[k],  p.torque[k],   velocity_estimate[k], angular_velocity_estimate[k],
          p.radius[k], p.mass[k],     p.liquid_volume[k],   p.material[k]};
}

/// The slots of `count` particles that process `rank` of `size` keeps where every process holds
/// them all: every size()-th from its rank (ParticleStore::compact's new_slot).
std::vector<std::uint32_t> every_nth_slot(std::size_t count, int rank, int size) {
  std::vector<std::uint32_t> new_slot(count, ParticleStore::removed_slot);
  std::uint32_t kept = 0;
  for (auto k = static_cast<std::size_t>(rank); k < count; k += static_cast<std::size_t>(size))
    new_slot[k] = kept++;
  return new_slot;
}

/// Records of pairs (a `pair` member, a PairKey) in the order of their ids.
template <class Record>
bool by_pair(const Record& a, const Record& b) noexcept {
  return std::tie(a.pair.low, a.pair.high) < std::tie(b.pair.low, b.pair.high);
}

/// Keeps the first `count` slots of every field.
void keep_first(ParticleStore& p, std::size_t count) {
  std::vector<std::uint32_t> new_slot(p.size(), ParticleStore::removed_slot);
  std::iota(new_slot.begin(), new_slot.begin() + static_cast<std::ptrdiff_t>(count), 0U);
  p.compact(new_slot);
}

/// Whether a process gets nothing from a migration.
bool sends_nothing(const std::vector<MovingParticle>& particles,
                   const std::vector<VerletList::IdHistory>& histories,
                   const std::vector<MovingWallLink>& links) noexcept {
  return particles.empty() && histories.empty() && links.empty();
}

std::vector<int> every_rank(int size) {
  std::vector<int> ranks(static_cast<std::size_t>(size));
  std::iota(ranks.begin(), ranks.end(), 0);
  return ranks;
}

}  // namespace

void FlowSimulation::sum_over_processes(FlowStatistics& s, std::size_t& linked) const {
  const ProcessGroup& group = *decomposition_->group;
  std::array<double, 8> sums{s.translational_energy, s.rotational_energy, s.potential_energy,
                             s.film_liquid,          s.bridge_liquid,     s.wall_bridge_liquid,
                             s.wall_film_taken,      s.removed_liquid};
  group.sum_in_place(std::span<double>(sums));
  std::tie(s.translational_energy, s.rotational_energy, s.potential_energy, s.film_liquid,
           s.bridge_liquid, s.wall_bridge_liquid, s.wall_film_taken, s.removed_liquid) =
      std::tuple_cat(sums);
  std::array<std::uint64_t, 5> counts{s.contacts, s.bridges, s.wall_contacts, s.wall_bridges,
                                      linked};
  group.sum_in_place(std::span<std::uint64_t>(counts));
  s.contacts = counts[0];
  s.bridges = counts[1];
  s.wall_contacts = counts[2];
  s.wall_bridges = counts[3];
  linked = counts[4];
  s.max_speed = group.max(s.max_speed);
}

void FlowSimulation::distribute_initial() {
  FlowDecomposition& d = *decomposition_;
  ParticleStore& p = particles_;
  d.particles = p.size();
  // Every process holds the whole set: each keeps every size()-th particle for the first cut,
  // which then sends every one to its region's process.
  p.compact(every_nth_slot(p.size(), d.group->rank(), d.group->size()));
  d.owned = p.size();
  velocity_estimate_.assign(d.owned, Vec3{});
  angular_velocity_estimate_.assign(d.owned, Vec3{});
  d.builds_since_balance = std::numeric_limits<std::uint64_t>::max();  // cut at the first build
  rebuild_decomposed();
}

void FlowSimulation::rebuild_decomposed() {
  rebuild_decomposed(list_.histories_by_id(particles_));
}

void FlowSimulation::rebuild_decomposed(std::vector<VerletList::IdHistory> histories) {
  FlowDecomposition& d = *decomposition_;
  const ProcessGroup& group = *d.group;
  ParticleStore& p = particles_;
  const Domain& domain = settings_.domain;

  // Each own particle's cost: itself and its pairs (a pair with history costs more).
  std::vector<double> weight(d.owned, 1.0);
  if (list_.built_for(p.size())) {
    for (std::size_t k = 0; k < d.owned; ++k) {
      for (std::size_t q = list_.pairs_from(k); q < list_.pairs_from(k + 1); ++q)
        weight[k] += list_.holds_history(q) ? 2.0 : 1.0;
    }
  }
  keep_first(p, d.owned);  // the ghosts are made anew
  velocity_estimate_.resize(d.owned);
  angular_velocity_estimate_.resize(d.owned);
  for (std::size_t k = 0; k < d.owned; ++k) wrap_into_domain(p.position[k], domain);

  // A new cut where the costs are uneven, not more often than every few builds. The costs are
  // the cost model's (a run then repeats bit for bit), or with balance_by_time each process's
  // measured time since the last cut, its particles weighted by its time per unit of cost.
  const double own_cost = std::accumulate(weight.begin(), weight.end(), 0.0);
  std::vector<double> costs(static_cast<std::size_t>(group.size()), 0.0);
  const double busy = d.compute_seconds - d.compute_seconds_at_balance;
  const bool timed = settings_.balance_by_time &&
                     d.builds_since_balance != std::numeric_limits<std::uint64_t>::max();
  costs[static_cast<std::size_t>(group.rank())] = timed ? busy : own_cost;
  group.sum_in_place(std::span<double>(costs));
  if (timed) {
    // Seconds per unit of cost here, over the run's mean: the weights keep the cost model's
    // scale, so that a process as fast as the mean keeps its particles' weights.
    std::vector<double> modelled(static_cast<std::size_t>(group.size()), 0.0);
    modelled[static_cast<std::size_t>(group.rank())] = own_cost;
    group.sum_in_place(std::span<double>(modelled));
    const double seconds = std::accumulate(costs.begin(), costs.end(), 0.0);
    const double cost = std::accumulate(modelled.begin(), modelled.end(), 0.0);
    if (own_cost > 0.0 && busy > 0.0 && seconds > 0.0 && cost > 0.0) {
      const double scale = (busy / own_cost) / (seconds / cost);
      for (double& w : weight) w *= scale;
    }
  }
  const double largest = *std::max_element(costs.begin(), costs.end());
  const double mean =
      std::accumulate(costs.begin(), costs.end(), 0.0) / static_cast<double>(costs.size());
  constexpr double tolerated_imbalance = 1.1;
  constexpr std::uint64_t builds_between_balances = 10;
  const bool balance =
      group.size() > 1 &&
      (d.builds_since_balance == std::numeric_limits<std::uint64_t>::max() ||
       (largest > tolerated_imbalance * mean && d.builds_since_balance >= builds_between_balances));
  std::vector<int> destination(d.owned, group.rank());
  if (balance) {
    destination = d.partition.balance(std::span<const Vec3>(p.position.data(), d.owned), weight);
    d.builds_since_balance = 0;
    d.compute_seconds_at_balance = d.compute_seconds;
    ++d.report.balances;
  } else {
    for (std::size_t k = 0; k < d.owned; ++k) destination[k] = d.partition.owner(p.position[k]);
    d.builds_since_balance = std::min(d.builds_since_balance, std::uint64_t{1} << 62U) + 1;
  }
  migrate(destination, histories, balance);

  // The reach and the cut-off over every process, then the ghosts of the new regions.
  reach_ = compute_reach();
  double max_radius = 0.0;
  for (std::size_t k = 0; k < d.owned; ++k) max_radius = std::max(max_radius, p.radius[k]);
  max_radius = group.max(max_radius);
  const double cut = 2.0 * max_radius + reach_ + settings_.skin;
  const std::vector<PartitionBox>& regions = d.partition.regions();
  d.halo.plan(p.position, d.owned, domain, regions, group.rank(), cut);
  create_ghosts();

  Domain box;
  box.lo = regions[static_cast<std::size_t>(group.rank())].lo - Vec3{cut, cut, cut};
  box.hi = regions[static_cast<std::size_t>(group.rank())].hi + Vec3{cut, cut, cut};
  RebuildReport report =
      list_.build_with_ghosts(p, d.owned, box, reach_, settings_.skin, histories);
  dropped_states_ += report.dropped_states;
  std::vector<bool> visited;
  permute_in_place(velocity_estimate_, report.order, visited);
  permute_in_place(angular_velocity_estimate_, report.order, visited);
  // The routes and the ghosts' slots follow the sort.
  std::vector<std::uint32_t> new_slot(report.order.size());
  for (std::size_t k = 0; k < report.order.size(); ++k)
    new_slot[report.order[k]] = static_cast<std::uint32_t>(k);
  for (Halo::Route& route : d.halo.routes())
    for (std::uint32_t& slot : route.slots) slot = new_slot[slot];
  for (std::vector<std::uint32_t>& slots : d.ghost_slots)
    for (std::uint32_t& slot : slots) slot = new_slot[slot];
  d.report.own_particles = d.owned;
  d.report.ghosts = p.size() - d.owned;
  d.report.peers = d.halo.peers().size();
}

FlowSimulation::WholeState FlowSimulation::gather_whole_state() const {
  const FlowDecomposition& d = *decomposition_;
  const ProcessGroup& group = *d.group;
  const ParticleStore& p = particles_;
  ProcessPart mine;
  mine.particles.reserve(d.owned);
  for (std::size_t k = 0; k < d.owned; ++k)
    mine.particles.push_back(moving_particle(p, velocity_estimate_, angular_velocity_estimate_, k));
  mine.histories = list_.histories_by_id(p);
  for (std::size_t w = 0; w < wall_states_.size(); ++w)
    for (const auto& [key, state] : wall_states_[w]) mine.links.push_back({w, key, state});
  mine.sums = wall_film_taken_;
  mine.sums.push_back(retired_wall_film_taken_);
  mine.sums.push_back(removed_liquid_);
  mine.sums.push_back(static_cast<double>(dropped_states_));
  std::vector<std::string> all = group.gather(packed(mine));
  mine = ProcessPart{};

  // The root holds the whole run several times over here: each message is freed once read, and
  // the particles' records once in the store, to keep the peak down.
  WholeState whole;
  if (!group.is_root()) return whole;
  std::vector<MovingParticle> particles;
  particles.reserve(d.particles);
  std::vector<VerletList::IdHistory> histories;
  whole.wall_states.resize(walls_.size());
  whole.wall_film_taken.assign(walls_.size(), 0.0);
  for (std::string& text : all) {  // in rank order: the sums do not depend on timing
    ByteReader in(text);
    const ProcessPart part = unpacked(in);
    std::string().swap(text);
    particles.insert(particles.end(), part.particles.begin(), part.particles.end());
    histories.insert(histories.end(), part.histories.begin(), part.histories.end());
    for (const MovingWallLink& l : part.links) whole.wall_states[l.wall].insert(l.key, l.state);
    const std::vector<double>& of_process = part.sums;
    for (std::size_t w = 0; w < walls_.size(); ++w) whole.wall_film_taken[w] += of_process[w];
    whole.retired_wall_film_taken += of_process[walls_.size()];
    whole.removed_liquid += of_process[walls_.size() + 1];
    whole.dropped_states += static_cast<std::uint64_t>(of_process[walls_.size() + 2]);
  }
  std::sort(particles.begin(), particles.end(),
            [](const MovingParticle& a, const MovingParticle& b) { return a.id < b.id; });
  whole.particles.reserve(particles.size());
  for (const MovingParticle& m : particles) append_particle(whole.particles, m);
  std::vector<MovingParticle>().swap(particles);
  whole.particles.set_next_id(p.next_id());

  // The histories as a list of their pairs under the slots of the id order (the lower id has
  // the lower slot, so each is oriented as the lower id sees it), each with the image shift that
  // joins its particles; the build positions far away make the next step rebuild the list.
  const std::vector<ParticleId>& ids = whole.particles.id;  // sorted
  const auto slot_of = [&ids](ParticleId id) {
    const auto at = std::lower_bound(ids.begin(), ids.end(), id);
    if (at == ids.end() || *at != id) throw std::logic_error("a history names a lost particle");
    return static_cast<std::uint32_t>(at - ids.begin());
  };
  std::sort(histories.begin(), histories.end(), by_pair<VerletList::IdHistory>);
  VerletList::Snapshot list;
  for (std::size_t code = 0; code < list.shifts.size(); ++code)
    list.shifts[code] = d.halo.shift(static_cast<ImageCode>(code));
  const std::size_t n = whole.particles.size();
  list.first_pair.assign(n + 1, 0);
  for (const VerletList::IdHistory& h : histories) {
    const std::uint32_t i = slot_of(h.pair.low);
    const std::uint32_t j = slot_of(h.pair.high);
    ImageCode image = no_image_shift;
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t code = 0; code < list.shifts.size(); ++code) {
      const Vec3 gap =
          whole.particles.position[j] + list.shifts[code] - whole.particles.position[i];
      if (dot(gap, gap) < nearest) {
        nearest = dot(gap, gap);
        image = static_cast<ImageCode>(code);
      }
    }
    ++list.first_pair[i + 1];
    list.pair_code.push_back(j | std::uint32_t{image} << pair_slot_bits);
    list.state_values.push_back(h.values);
    list.state_flags.push_back(h.flags);
  }
  for (std::size_t i = 0; i < n; ++i) list.first_pair[i + 1] += list.first_pair[i];
  constexpr float far = 1e30F;
  list.position_at_build.assign(n, {far, far, far});
  list.skin = settings_.skin;
  list.build_count = list_.build_count();
  whole.list.restore(std::move(list));
  return whole;
}

std::optional<FlowSimulation> FlowSimulation::whole_view() const {
  WholeState whole = gather_whole_state();
  // The walls' loads: each process holds its own particles' share. None between a change of
  // the walls and the next evaluation (every process alike): then the view has none either.
  const bool loaded = wall_loads_.size() == walls_.size();
  std::vector<double> loads(loaded ? 6 * walls_.size() : 0, 0.0);
  for (std::size_t w = 0; loaded && w < walls_.size(); ++w) {
    const WallLoad& l = wall_loads_[w];
    const std::array<double, 6> v = {l.force.x,  l.force.y,  l.force.z,
                                     l.torque.x, l.torque.y, l.torque.z};
    std::copy(v.begin(), v.end(), loads.begin() + static_cast<std::ptrdiff_t>(6 * w));
  }
  decomposition_->group->sum_in_place(std::span<double>(loads));
  if (!decomposition_->group->is_root()) return std::nullopt;
  std::optional<FlowSimulation> view(FlowSimulation(WholeViewOf{}, *this, std::move(whole)));
  if (loaded) {
    view->wall_loads_.resize(walls_.size());
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      view->wall_loads_[w] = {{loads[6 * w], loads[6 * w + 1], loads[6 * w + 2]},
                              {loads[6 * w + 3], loads[6 * w + 4], loads[6 * w + 5]}};
    }
  }
  return view;
}

FlowSimulation::FlowSimulation(WholeViewOf, const FlowSimulation& divided, WholeState whole)
    : materials_(divided.materials_),
      law_(divided.law_),
      model_(divided.model_),
      walls_(divided.walls_),
      wall_materials_(divided.wall_materials_),
      wall_states_(walls_.size()),
      settings_(divided.settings_),
      wall_film_taken_(walls_.size(), 0.0),
      reach_(divided.reach_),
      wet_(divided.wet_),
      time_(divided.time_),
      step_count_(divided.step_count_) {
  settings_.processes = nullptr;
  adopt_whole_state(std::move(whole));
}

void FlowSimulation::adopt_whole_state(WholeState whole) {
  particles_ = std::move(whole.particles);
  velocity_estimate_.assign(particles_.size(), Vec3{});
  angular_velocity_estimate_.assign(particles_.size(), Vec3{});
  list_ = std::move(whole.list);
  wall_states_ = std::move(whole.wall_states);
  wall_film_taken_ = std::move(whole.wall_film_taken);
  retired_wall_film_taken_ = whole.retired_wall_film_taken;
  removed_liquid_ = whole.removed_liquid;
  dropped_states_ = whole.dropped_states;
  place_walls();
}

void FlowSimulation::distribute_whole_state(WholeState whole) {
  FlowDecomposition& d = *decomposition_;
  const ProcessGroup& group = *d.group;
  std::vector<VerletList::IdHistory> histories = whole.list.histories_by_id(whole.particles);
  particles_ = std::move(whole.particles);
  ParticleStore& p = particles_;
  d.particles = p.size();
  // As at the start: every size()-th particle here, then the first cut.
  const std::vector<std::uint32_t> new_slot = every_nth_slot(p.size(), group.rank(), group.size());
  std::unordered_map<ParticleId, bool> here;
  for (std::size_t k = 0; k < p.size(); ++k)
    here.emplace(p.id[k], new_slot[k] != ParticleStore::removed_slot);
  p.compact(new_slot);
  d.owned = p.size();
  std::erase_if(histories, [&](const VerletList::IdHistory& h) { return !here.at(h.pair.low); });
  for (auto& links : whole.wall_states)
    links.erase_if(
        [&](const WallLinkKey& key, const WallContactState&) { return !here.at(key.id); });
  wall_states_ = std::move(whole.wall_states);
  // The liquid sums on the root alone (the statistics add the processes' up).
  const bool root = group.is_root();
  wall_film_taken_ = std::move(whole.wall_film_taken);
  if (!root) std::fill(wall_film_taken_.begin(), wall_film_taken_.end(), 0.0);
  retired_wall_film_taken_ = root ? whole.retired_wall_film_taken : 0.0;
  removed_liquid_ = root ? whole.removed_liquid : 0.0;
  dropped_states_ = root ? whole.dropped_states : 0;
  velocity_estimate_.assign(d.owned, Vec3{});  // recomputed at the start of the next step
  angular_velocity_estimate_.assign(d.owned, Vec3{});
  list_ = VerletList{};
  d.builds_since_balance = std::numeric_limits<std::uint64_t>::max();
  rebuild_decomposed(std::move(histories));
}

std::vector<std::uint64_t> FlowSimulation::change_whole_run(
    const std::function<std::vector<std::uint64_t>(FlowSimulation& whole)>& change) {
  if (decomposition_ == nullptr) return change(*this);
  const ProcessGroup& group = *decomposition_->group;
  std::vector<std::string> shares;
  std::vector<std::uint64_t> counts;
  {
    std::optional<FlowSimulation> whole = whole_view();
    group.on_root([&] {
      counts = change(*whole);
      shares = whole->shares_of_processes(group.size());
    });
  }
  take_share(group.scatter(shares));
  std::string packed_counts;
  pack_all(packed_counts, counts);
  const std::string shared_counts = group.broadcast(packed_counts);
  ByteReader in(shared_counts);
  return unpack_all<std::uint64_t>(in);
}

std::vector<std::string> FlowSimulation::shares_of_processes(int size) const {
  const ParticleStore& p = particles_;
  const auto processes = static_cast<std::size_t>(size);
  std::vector<ProcessPart> parts(processes);
  std::unordered_map<ParticleId, std::size_t> process_of;
  for (std::size_t k = 0; k < p.size(); ++k) {
    process_of.emplace(p.id[k], k % processes);  // every size()-th, as at the start
    parts[k % processes].particles.push_back(
        moving_particle(p, velocity_estimate_, angular_velocity_estimate_, k));
  }
  for (const VerletList::IdHistory& h : list_.histories_by_id(p))
    parts[process_of.at(h.pair.low)].histories.push_back(h);
  for (std::size_t w = 0; w < wall_states_.size(); ++w)
    for (const auto& [key, state] : wall_states_[w])
      parts[process_of.at(key.id)].links.push_back({w, key, state});
  // The sums on the root alone (the statistics add the processes' up).
  for (ProcessPart& part : parts) part.sums.assign(walls_.size() + 3, 0.0);
  std::vector<double>& root_sums = parts.front().sums;
  std::copy(wall_film_taken_.begin(), wall_film_taken_.end(), root_sums.begin());
  root_sums[walls_.size()] = retired_wall_film_taken_;
  root_sums[walls_.size() + 1] = removed_liquid_;
  root_sums[walls_.size() + 2] = static_cast<double>(dropped_states_);
  std::vector<std::string> shares;
  for (const ProcessPart& part : parts) {
    std::string share;
    pack_value(share, static_cast<std::uint64_t>(p.size()));
    pack_value(share, p.next_id());
    shares.push_back(share + packed(part));
  }
  return shares;
}

void FlowSimulation::take_share(const std::string& share) {
  FlowDecomposition& d = *decomposition_;
  ByteReader in(share);
  const auto total = in.value<std::uint64_t>();
  const auto next_id = in.value<ParticleId>();
  ProcessPart part = unpacked(in);
  ParticleStore p;
  velocity_estimate_.clear();
  angular_velocity_estimate_.clear();
  for (const MovingParticle& m : part.particles) {
    append_particle(p, m);
    velocity_estimate_.push_back(m.velocity_estimate);
    angular_velocity_estimate_.push_back(m.angular_velocity_estimate);
  }
  p.set_next_id(next_id);
  particles_ = std::move(p);
  d.particles = total;
  d.owned = particles_.size();
  wall_states_.assign(walls_.size(), {});
  for (const MovingWallLink& l : part.links) wall_states_[l.wall].insert(l.key, l.state);
  const std::vector<double>& sums = part.sums;
  wall_film_taken_.assign(sums.begin(), sums.begin() + static_cast<std::ptrdiff_t>(walls_.size()));
  retired_wall_film_taken_ = sums[walls_.size()];
  removed_liquid_ = sums[walls_.size() + 1];
  dropped_states_ = static_cast<std::uint64_t>(sums[walls_.size() + 2]);
  list_ = VerletList{};
  d.builds_since_balance = std::numeric_limits<std::uint64_t>::max();  // a cut for the new set
  rebuild_decomposed(std::move(part.histories));
}

void FlowSimulation::migrate(const std::vector<int>& destination,
                             std::vector<VerletList::IdHistory>& histories, bool new_regions) {
  FlowDecomposition& d = *decomposition_;
  const ProcessGroup& group = *d.group;
  ParticleStore& p = particles_;
  const int self = group.rank();
  const auto size = static_cast<std::size_t>(group.size());

  std::vector<std::vector<MovingParticle>> particles(size);
  std::vector<std::vector<VerletList::IdHistory>> pair_histories(size);
  std::vector<std::vector<MovingWallLink>> links(size);
  std::unordered_map<ParticleId, int> leaving;
  std::vector<std::uint32_t> new_slot(d.owned, ParticleStore::removed_slot);
  std::uint32_t staying = 0;
  for (std::size_t k = 0; k < d.owned; ++k) {
    const int to = destination[k];
    if (to == self) {
      new_slot[k] = staying++;
      continue;
    }
    leaving.emplace(p.id[k], to);
    particles[static_cast<std::size_t>(to)].push_back(
        moving_particle(p, velocity_estimate_, angular_velocity_estimate_, k));
  }
  // A pair's history goes with the particle of its lower id (its new owner evaluates the pair).
  std::erase_if(histories, [&](const VerletList::IdHistory& h) {
    const auto it = leaving.find(h.pair.low);
    if (it == leaving.end()) return false;
    pair_histories[static_cast<std::size_t>(it->second)].push_back(h);
    return true;
  });
  for (std::size_t w = 0; w < wall_states_.size(); ++w) {
    wall_states_[w].erase_if([&](const WallLinkKey& key, const WallContactState& state) {
      const auto it = leaving.find(key.id);
      if (it == leaving.end()) return false;
      links[static_cast<std::size_t>(it->second)].push_back({w, key, state});
      return true;
    });
  }
  std::vector<std::string> sends(size);
  for (std::size_t r = 0; r < size; ++r) {
    pack_all(sends[r], particles[r]);
    pack_all(sends[r], pair_histories[r]);
    pack_all(sends[r], links[r]);
  }
  p.compact(new_slot);
  std::erase_if(velocity_estimate_, [&, k = std::size_t{0}](const Vec3&) mutable {
    return new_slot[k++] == ParticleStore::removed_slot;
  });
  std::erase_if(angular_velocity_estimate_, [&, k = std::size_t{0}](const Vec3&) mutable {
    return new_slot[k++] == ParticleStore::removed_slot;
  });

  // Between two builds in the same regions a particle moves less than the skin, so it lands in
  // a region within the cut-off of this one: a peer of the last halo. Every process is sent to
  // after a new cut, or where a particle went farther (a safety net that one reduction decides).
  std::vector<int> peers = every_rank(group.size());
  if (!new_regions) {
    const std::vector<int>& near = d.halo.peers();  // ascending, as every_rank
    bool farther = false;
    for (std::size_t r = 0; r < size; ++r) {
      const auto rank = static_cast<int>(r);
      if (rank != self && !sends_nothing(particles[r], pair_histories[r], links[r]) &&
          !std::binary_search(near.begin(), near.end(), rank))
        farther = true;
    }
    if (!group.any(farther)) peers = near;
  }
  std::vector<std::string> to_peers;
  to_peers.reserve(peers.size());
  for (const int peer : peers) to_peers.push_back(std::move(sends[static_cast<std::size_t>(peer)]));
  std::vector<std::string> received;
  {
    ScopeTimer timer(d.report.exchange_seconds);
    for (const std::string& m : to_peers) d.report.bytes_sent += static_cast<double>(m.size());
    received = group.exchange(peers, to_peers);
  }
  // In rank order: the slots, and so the run, do not depend on the messages' timing.
  for (const std::string& message : received) {
    ByteReader in(message);
    for (const MovingParticle& m : unpack_all<MovingParticle>(in)) {
      append_particle(p, m);
      velocity_estimate_.push_back(m.velocity_estimate);
      angular_velocity_estimate_.push_back(m.angular_velocity_estimate);
      ++d.report.migrations;
    }
    for (const VerletList::IdHistory& h : unpack_all<VerletList::IdHistory>(in))
      histories.push_back(h);
    for (const MovingWallLink& l : unpack_all<MovingWallLink>(in))
      wall_states_[l.wall].insert(l.key, l.state);
  }
  d.owned = p.size();
}

void FlowSimulation::create_ghosts() {
  FlowDecomposition& d = *decomposition_;
  ParticleStore& p = particles_;
  const std::vector<Halo::Route>& routes = d.halo.routes();
  std::vector<std::string> sends(routes.size());
  for (std::size_t r = 0; r < routes.size(); ++r) {
    std::vector<MovingParticle> records;
    records.reserve(routes[r].slots.size());
    for (std::size_t g = 0; g < routes[r].slots.size(); ++g) {
      MovingParticle m =
          moving_particle(p, velocity_estimate_, angular_velocity_estimate_, routes[r].slots[g]);
      m.position += d.halo.shift(routes[r].images[g]);
      records.push_back(m);
    }
    pack_all(sends[r], records);
  }
  std::vector<std::string> received;
  {
    ScopeTimer timer(d.report.exchange_seconds);
    for (const std::string& s : sends) d.report.bytes_sent += static_cast<double>(s.size());
    received = d.group->exchange(d.halo.peers(), sends);
  }
  d.ghost_slots.assign(routes.size(), {});
  for (std::size_t r = 0; r < received.size(); ++r) {
    ByteReader in(received[r]);
    for (const MovingParticle& g : unpack_all<MovingParticle>(in)) {
      d.ghost_slots[r].push_back(static_cast<std::uint32_t>(p.size()));
      append_particle(p, g);
      velocity_estimate_.push_back(g.velocity_estimate);
      angular_velocity_estimate_.push_back(g.angular_velocity_estimate);
    }
  }
}

std::size_t FlowSimulation::ghost_bytes() const noexcept {
  if (decomposition_ == nullptr) return 0;
  const FlowDecomposition& d = *decomposition_;
  const ParticleStore& p = particles_;
  constexpr std::size_t per_slot =
      sizeof(ParticleId) + 5 * sizeof(Vec3) + 3 * sizeof(double) + sizeof(MaterialIndex) +
      2 * sizeof(Vec3) /* predicted velocities */ + 3 * sizeof(float) /* build position */ +
      sizeof(std::uint32_t) /* pair range */ + sizeof(double) /* film change */;
  std::size_t bytes = (p.size() - d.owned) * per_slot;
  for (const std::vector<std::uint32_t>& slots : d.ghost_slots)
    bytes += slots.capacity() * sizeof(std::uint32_t);
  for (const Halo::Route& route : d.halo.routes())
    bytes += route.slots.capacity() * sizeof(std::uint32_t) + route.images.capacity();
  for (const std::vector<std::string>* buffers : {&d.ghost_sends, &d.ghost_receives})
    for (const std::string& buffer : *buffers) bytes += buffer.capacity();
  return bytes;
}

void FlowSimulation::update_ghosts() {
  FlowDecomposition& d = *decomposition_;
  ParticleStore& p = particles_;
  const GhostFields fields = ghost_fields(wet_, model_);
  const std::vector<Halo::Route>& routes = d.halo.routes();
  std::vector<std::string>& sends = d.ghost_sends;
  sends.resize(routes.size());
  for (std::size_t r = 0; r < routes.size(); ++r) {
    sends[r].resize(routes[r].slots.size() * fields.update_size());
    RecordWriter out(sends[r]);
    for (std::size_t g = 0; g < routes[r].slots.size(); ++g) {
      const std::uint32_t k = routes[r].slots[g];
      out.put(p.position[k] + d.halo.shift(routes[r].images[g]));
      out.put(velocity_estimate_[k]);
      out.put(angular_velocity_estimate_[k]);
      if (fields.liquid) out.put(p.liquid_volume[k]);
    }
  }
  std::vector<std::string>& received = d.ghost_receives;
  {
    ScopeTimer timer(d.report.exchange_seconds);
    for (const std::string& m : sends) d.report.bytes_sent += static_cast<double>(m.size());
    std::vector<std::size_t> sizes;
    for (const std::vector<std::uint32_t>& slots : d.ghost_slots)
      sizes.push_back(slots.size() * fields.update_size());
    d.group->exchange(d.halo.peers(), sends, sizes, received);
  }
  for (std::size_t r = 0; r < received.size(); ++r) {
    RecordReader in(received[r]);
    for (const std::uint32_t slot : d.ghost_slots[r]) {
      p.position[slot] = in.get<Vec3>();
      velocity_estimate_[slot] = in.get<Vec3>();
      angular_velocity_estimate_[slot] = in.get<Vec3>();
      if (fields.liquid) p.liquid_volume[slot] = in.get<double>();
    }
  }
}

void FlowSimulation::return_ghost_forces() {
  FlowDecomposition& d = *decomposition_;
  ParticleStore& p = particles_;
  const GhostFields fields = ghost_fields(wet_, model_);
  std::vector<std::string>& sends = d.ghost_sends;
  sends.resize(d.ghost_slots.size());
  for (std::size_t r = 0; r < d.ghost_slots.size(); ++r) {
    sends[r].resize(d.ghost_slots[r].size() * fields.return_size());
    RecordWriter out(sends[r]);
    for (const std::uint32_t slot : d.ghost_slots[r]) {
      const std::size_t g = slot - d.owned;
      out.put(p.force[slot]);
      out.put(p.torque[slot]);
      if (fields.jumps) {
        out.put(d.ghost_velocity_jump[g]);
        out.put(d.ghost_position_jump[g]);
      }
      if (fields.liquid) out.put(scratch_.ghost_liquid_change[g]);
    }
  }
  std::vector<std::string>& received = d.ghost_receives;
  {
    ScopeTimer timer(d.report.exchange_seconds);
    for (const std::string& m : sends) d.report.bytes_sent += static_cast<double>(m.size());
    std::vector<std::size_t> sizes;
    for (const Halo::Route& route : d.halo.routes())
      sizes.push_back(route.slots.size() * fields.return_size());
    d.group->exchange(d.halo.peers(), sends, sizes, received);
  }
  // Jumps are applied after the closing kick (compute_forces_decomposed): kept per own slot.
  if (fields.jumps) {
    d.returned_velocity_jump.assign(d.owned, Vec3{});
    d.returned_position_jump.assign(d.owned, Vec3{});
  }
  const std::vector<Halo::Route>& routes = d.halo.routes();
  for (std::size_t r = 0; r < received.size(); ++r) {
    RecordReader in(received[r]);
    for (const std::uint32_t k : routes[r].slots) {
      p.force[k] += in.get<Vec3>();
      p.torque[k] += in.get<Vec3>();
      if (fields.jumps) {
        d.returned_velocity_jump[k] += in.get<Vec3>();
        d.returned_position_jump[k] += in.get<Vec3>();
      }
      // A dry model's films never change: the +0 it would add changes none of them.
      if (fields.liquid) p.liquid_volume[k] += in.get<double>();
    }
  }
}

FlowSimulation::SlotMotion FlowSimulation::current_motion() const {
  const ParticleStore& p = particles_;
  SlotMotion m{p.velocity, p.angular_velocity, p.liquid_volume};
  if (decomposition_ == nullptr) return m;
  // The owners' values onto their ghosts, as update_ghosts sends the predicted ones.
  const FlowDecomposition& d = *decomposition_;
  constexpr std::size_t record = 2 * sizeof(Vec3) + sizeof(double);
  const std::vector<Halo::Route>& routes = d.halo.routes();
  std::vector<std::string> sends(routes.size());
  for (std::size_t r = 0; r < routes.size(); ++r) {
    sends[r].resize(routes[r].slots.size() * record);
    RecordWriter out(sends[r]);
    for (const std::uint32_t k : routes[r].slots) {
      out.put(p.velocity[k]);
      out.put(p.angular_velocity[k]);
      out.put(p.liquid_volume[k]);
    }
  }
  std::vector<std::size_t> sizes;
  sizes.reserve(d.ghost_slots.size());
  for (const std::vector<std::uint32_t>& slots : d.ghost_slots)
    sizes.push_back(slots.size() * record);
  std::vector<std::string> received;
  d.group->exchange(d.halo.peers(), sends, sizes, received);
  for (std::size_t r = 0; r < received.size(); ++r) {
    RecordReader in(received[r]);
    for (const std::uint32_t slot : d.ghost_slots[r]) {
      m.velocity[slot] = in.get<Vec3>();
      m.angular_velocity[slot] = in.get<Vec3>();
      m.film[slot] = in.get<double>();
    }
  }
  return m;
}

std::vector<std::uint32_t> FlowSimulation::own_coordination() const {
  std::vector<std::uint32_t> z = coordination();
  if (decomposition_ == nullptr) return z;
  // Each ghost's count back to its owner, as return_ghost_forces returns the forces.
  const FlowDecomposition& d = *decomposition_;
  std::vector<std::string> sends(d.ghost_slots.size());
  for (std::size_t r = 0; r < d.ghost_slots.size(); ++r) {
    sends[r].resize(d.ghost_slots[r].size() * sizeof(std::uint32_t));
    RecordWriter out(sends[r]);
    for (const std::uint32_t slot : d.ghost_slots[r]) out.put(z[slot]);
  }
  const std::vector<Halo::Route>& routes = d.halo.routes();
  std::vector<std::size_t> sizes;
  sizes.reserve(routes.size());
  for (const Halo::Route& route : routes)
    sizes.push_back(route.slots.size() * sizeof(std::uint32_t));
  std::vector<std::string> received;
  d.group->exchange(d.halo.peers(), sends, sizes, received);
  for (std::size_t r = 0; r < received.size(); ++r) {
    RecordReader in(received[r]);
    for (const std::uint32_t k : routes[r].slots) z[k] += in.get<std::uint32_t>();
  }
  z.resize(d.owned);
  return z;
}

void FlowSimulation::compute_forces_decomposed(bool closing_kick) {
  FlowDecomposition& d = *decomposition_;
  // This process's own work, its messages' time (waits included) taken out.
  const auto started = std::chrono::steady_clock::now();
  const double in_messages = d.report.exchange_seconds;
  compute_forces_of_region(closing_kick);
  d.compute_seconds +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count() -
      (d.report.exchange_seconds - in_messages);
}

void FlowSimulation::compute_forces_of_region(bool closing_kick) {
  FlowDecomposition& d = *decomposition_;
  ParticleStore& p = particles_;
  const bool jumps = ghost_fields(wet_, model_).jumps;  // a model without them has no impulses
  update_ghosts();
  const std::size_t n = p.size();
  const std::size_t owned = d.owned;
  for (std::size_t g = owned; g < n; ++g) {
    p.force[g] = {};
    p.torque[g] = {};
  }
  if (wet_) {
    d.film_at_start.assign(p.liquid_volume.begin(),
                           p.liquid_volume.begin() + static_cast<std::ptrdiff_t>(owned));
  }
  scratch_.ghosts_from = owned;
  scratch_.ghost_liquid_change.assign(n - owned, 0.0);

  const std::size_t finish_blocks = start_wall_evaluation(owned);
  std::visit(
      [&](const auto& model, const auto& law) {
        // The own particles are finished once the ghosts' owners have their forces back.
        accumulate_list_pair_forces(model, law, p, velocity_estimate_, angular_velocity_estimate_,
                                    list_, materials_, settings_.time_step, reach_, wet_,
                                    settings_.threads, scratch_,
                                    [](std::size_t, std::size_t, std::size_t) {});
        if (jumps) {
          d.ghost_velocity_jump.assign(n - owned, Vec3{});
          d.ghost_position_jump.assign(n - owned, Vec3{});
        }
        for (const std::vector<PendingImpulse>& of_thread : scratch_.impulses) {
          if (!jumps && !of_thread.empty())
            throw std::logic_error("a rebound impulse from a model without a gap rebound");
          for (const PendingImpulse& e : of_thread) {
            if (e.j < owned) continue;  // the lower slot is always an own particle
            const Vec3 dv = e.normal * (e.impulse * p.inverse_mass(e.j));
            d.ghost_velocity_jump[e.j - owned] += dv;
            d.ghost_position_jump[e.j - owned] += dv * e.lead_time;
          }
        }
        return_ghost_forces();
        if constexpr (requires(const PairGeometry& g) { model.candidate_share_i(g, 0.0); }) {
          if (wet_) resolve_shortages_decomposed();
        }
      },
      model_, law_);
  finish_own_particles(closing_kick);

  // The rebounds after the closing kick, as on one process: this process's pairs in pair
  // order, then the jumps its ghosts took elsewhere.
  for (const std::vector<PendingImpulse>& of_thread : scratch_.impulses) {
    for (const PendingImpulse& e : of_thread) {
      const Vec3 dv_i = e.normal * (-e.impulse * p.inverse_mass(e.i));
      p.velocity[e.i] += dv_i;
      p.position[e.i] += dv_i * e.lead_time;
      if (e.j >= owned) continue;
      const Vec3 dv_j = e.normal * (e.impulse * p.inverse_mass(e.j));
      p.velocity[e.j] += dv_j;
      p.position[e.j] += dv_j * e.lead_time;
    }
  }
  if (jumps) {
    for (std::size_t k = 0; k < owned; ++k) {
      p.velocity[k] += d.returned_velocity_jump[k];
      p.position[k] += d.returned_position_jump[k];
    }
  }

  finish_wall_evaluation(finish_blocks);
}

void FlowSimulation::resolve_shortages_decomposed() {
  FlowDecomposition& d = *decomposition_;
  const ProcessGroup& group = *d.group;
  ParticleStore& p = particles_;
  bool short_here = false;
  for (std::size_t k = 0; k < d.owned; ++k) short_here = short_here || p.liquid_volume[k] < 0.0;
  bool any_short = false;
  {
    ScopeTimer timer(d.report.exchange_seconds);  // a wait for the slowest process
    any_short = group.any(short_here);
  }
  if (!any_short) return;

  // The short particles, with their films at the start and their net changes, from their owners.
  struct ShortParticle {
    ParticleId id = 0;
    double film = 0.0;
    double change = 0.0;
  };
  std::vector<ShortParticle> mine;
  for (std::size_t k = 0; k < d.owned; ++k) {
    if (p.liquid_volume[k] < 0.0)
      mine.push_back({p.id[k], d.film_at_start[k], p.liquid_volume[k] - d.film_at_start[k]});
  }
  std::string packed;
  pack_all(packed, mine);
  std::unordered_map<ParticleId, ShortParticle> short_of_liquid;
  for (const std::string& message : group.all_gather(packed)) {
    ByteReader in(message);
    for (const ShortParticle& s : unpack_all<ShortParticle>(in)) short_of_liquid.emplace(s.id, s);
  }

  // Every bridge formed in this evaluation with a short particle, from the process that
  // evaluated it: the shares it took from each film.
  struct Formation {
    PairKey pair;
    double from_low = 0.0;
    double from_high = 0.0;
  };
  std::vector<Formation> formed;
  std::vector<std::size_t> formed_at;  // list index of each of `formed`
  std::visit(
      [&](const auto& model) {
        if constexpr (requires(const PairGeometry& g) { model.candidate_share_i(g, 0.0); }) {
          for (std::uint32_t i = 0; i < d.owned; ++i) {
            for (std::size_t k = list_.pairs_from(i); k < list_.pairs_from(i + 1); ++k) {
              const std::uint32_t j = list_.second(k);
              if ((list_.state_flags()[k] & pair_flag::bridge_formed_now) == 0) continue;
              if (!short_of_liquid.contains(p.id[i]) && !short_of_liquid.contains(p.id[j]))
                continue;
              // The films at the start of the evaluation: an own particle's as kept, a ghost's
              // as its owner sent it (the loop left it unchanged).
              const double film_i = d.film_at_start[i];
              const double film_j = j < d.owned ? d.film_at_start[j] : p.liquid_volume[j];
              PairGeometry radii;
              radii.radius_i = p.radius[i];
              radii.radius_j = p.radius[j];
              const double from_i = taken_from_film(film_i, model.candidate_share_i(radii, film_i));
              const double from_j = taken_from_film(film_j, model.candidate_share_j(radii, film_j));
              const bool i_low = p.id[i] < p.id[j];
              formed.push_back({PairKey::of(p.id[i], p.id[j]), i_low ? from_i : from_j,
                                i_low ? from_j : from_i});
              formed_at.push_back(k);
            }
          }
        }
      },
      model_);
  std::string packed_formed;
  pack_all(packed_formed, formed);
  std::vector<Formation> all;
  for (const std::string& message : group.all_gather(packed_formed)) {
    ByteReader in(message);
    for (const Formation& f : unpack_all<Formation>(in)) all.push_back(f);
  }
  std::sort(all.begin(), all.end(), by_pair<Formation>);

  // Each short particle's shares scaled to what it holds, the last one taking the exact
  // remainder (neighbor/list_pair_loop.hpp); every process computes the same from the same list.
  std::unordered_map<ParticleId, std::vector<double*>> shares;
  for (Formation& f : all) {
    if (short_of_liquid.contains(f.pair.low)) shares[f.pair.low].push_back(&f.from_low);
    if (short_of_liquid.contains(f.pair.high)) shares[f.pair.high].push_back(&f.from_high);
  }
  for (auto& [id, of_particle] : shares) {
    if (of_particle.size() < 2) continue;
    const ShortParticle& s = short_of_liquid.at(id);
    double requested = 0.0;
    for (const double* share : of_particle) requested += *share;
    const double available = std::max(0.0, s.film + s.change + requested);
    const double scale = available / requested;
    double given = 0.0;
    for (std::size_t r = 0; r < of_particle.size(); ++r) {
      double& share = *of_particle[r];
      share = r + 1 < of_particle.size() ? share * scale : std::max(0.0, available - given);
      given += share;
    }
  }
  for (std::size_t k = 0; k < d.owned; ++k) {
    const auto it = shares.find(p.id[k]);
    if (it == shares.end() || it->second.size() < 2) continue;
    p.liquid_volume[k] = 0.0;
    ++scratch_.shortages;
  }
  for (std::size_t f = 0; f < formed.size(); ++f) {
    const auto it = std::lower_bound(all.begin(), all.end(), formed[f], by_pair<Formation>);
    PairState s = list_.state(formed_at[f]);
    set_bridge_volume(s, it->from_low + it->from_high);
    list_.set_state(formed_at[f], s);
  }
}

}  // namespace pendular
