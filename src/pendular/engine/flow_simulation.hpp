#pragma once
// The many-particle engine: the same particle store, pair kernel and models as the two-sphere
// experiments, with a Verlet cell list (periodic boundaries), OpenMP threads, gravity and walls.
// One step is velocity-Verlet as in `Simulation`: half kick, drift, (rebuild the list if a
// particle moved more than half the skin), forces at the predicted velocities, half kick.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "pendular/contact/contact_law.hpp"
#include "pendular/contact/material.hpp"
#include "pendular/core/pair_history.hpp"
#include "pendular/core/particle_store.hpp"
#include "pendular/core/process_group.hpp"
#include "pendular/engine/flow_decomposition.hpp"
#include "pendular/engine/wall_links.hpp"
#include "pendular/integrate/verlet_passes_simd.hpp"
#include "pendular/liquid/pair_model.hpp"
#include "pendular/liquid/wall_liquid.hpp"
#include "pendular/neighbor/domain.hpp"
#include "pendular/neighbor/list_pair_loop.hpp"
#include "pendular/neighbor/verlet_list.hpp"
#include "pendular/walls/wall.hpp"

namespace pendular {

class CheckpointWriter;  // checkpoint serialisation (flow_checkpoint.cpp)

struct FlowSettings {
  Domain domain;
  Vec3 gravity;            ///< m/s^2
  double time_step = 0.0;  ///< s
  double skin = 0.0;       ///< m, Verlet skin
  int threads = 1;
  /// Where set, the domain is cut into one region per process of the group and each process
  /// runs its region's particles (one process too: the decomposed path, periodic images as
  /// ghosts). Every process passes the same particles; each keeps its region's.
  const ProcessGroup* processes = nullptr;
  /// A decomposed run's cut weighs each particle's modelled cost by its process's measured
  /// compute time per unit of cost (cores of unequal speed, costs the model misjudges); the
  /// cuts then follow timing, so a run does not repeat bit for bit. Otherwise the cost model.
  bool balance_by_time = false;
};

/// Global quantities of the current state (the CSV time series).
struct FlowStatistics {
  double translational_energy = 0.0;  ///< J
  double rotational_energy = 0.0;     ///< J
  double potential_energy = 0.0;      ///< J, m g.x relative to the origin (gravity only)
  double max_speed = 0.0;             ///< m/s
  std::size_t contacts = 0;           ///< solid particle-particle contacts
  std::size_t bridges = 0;            ///< liquid bridges
  std::size_t wall_contacts = 0;      ///< solid particle-wall contacts
  double film_liquid = 0.0;           ///< m^3 in films
  double bridge_liquid = 0.0;         ///< m^3 in bridges
  double mean_coordination = 0.0;     ///< (2 contacts-or-bridges) / particles
  std::size_t wall_bridges = 0;       ///< particle-wall liquid bridges
  double wall_bridge_liquid = 0.0;    ///< m^3 in particle-wall bridges
  /// m^3 net taken from the walls' films: film + bridge + wall-bridge liquid minus this is
  /// conserved
  double wall_film_taken = 0.0;
  /// m^3 that left the run with deleted particles (their films and bridges): film + bridge +
  /// wall-bridge liquid - wall_film_taken + this is conserved
  double removed_liquid = 0.0;
};

class FlowSimulation {
 public:
  FlowSimulation(ParticleStore particles, MaterialPairTable materials, AnyContactLaw law,
                 AnyPairModel model, std::vector<Wall> walls, FlowSettings settings);

  void step();

  /// This process's particles: slots [0, own_count()) its own, the rest (decomposed runs only)
  /// ghosts, copies of particles another process owns or periodic images.
  [[nodiscard]] const ParticleStore& particles() const noexcept { return particles_; }
  /// The same store, to steer a run between steps (the Python module's views). A step reads the
  /// velocities and angular velocities afresh, so they may be written; positions, radii, masses
  /// and films carry invariants (the neighbour list's build positions, the reach, the liquid's
  /// sum) and are not to be written through it.
  [[nodiscard]] ParticleStore& steerable_particles() noexcept { return particles_; }
  [[nodiscard]] std::size_t own_count() const noexcept {
    return decomposition_ ? decomposition_->owned : particles_.size();
  }
  /// The particles of the whole run (every process's own).
  [[nodiscard]] std::size_t particle_count() const noexcept {
    return decomposition_ ? decomposition_->particles : particles_.size();
  }
  [[nodiscard]] bool decomposed() const noexcept { return decomposition_ != nullptr; }
  /// The whole run as one undivided engine holds it, on the root of a decomposed run (nothing
  /// elsewhere): every particle in id order, the pair histories, wall links and liquid sums,
  /// for what reads the whole state (frames, analyses). Not for stepping. Collective.
  [[nodiscard]] std::optional<FlowSimulation> whole_view() const;
  /// What this process's ghosts hold: their slots in the store and beside it (predicted
  /// velocities, build positions, pair ranges), the routes and the per-step message buffers
  /// (0 for an undivided run).
  [[nodiscard]] std::size_t ghost_bytes() const noexcept;
  /// This process's share of a decomposed run (null otherwise).
  [[nodiscard]] const DecompositionReport* decomposition_report() const noexcept {
    return decomposition_ ? &decomposition_->report : nullptr;
  }
  [[nodiscard]] const VerletList& neighbors() const noexcept { return list_; }
  [[nodiscard]] const std::vector<Wall>& walls() const noexcept { return walls_; }
  /// What this process's particles exerted on each wall in the last force evaluation (torques
  /// about load_reference_point of the wall where it is now; a Davis rebound's impulse as its
  /// mean force over the step). A decomposed run's processes each hold their own particles'.
  [[nodiscard]] const std::vector<WallLoad>& wall_loads() const noexcept { return wall_loads_; }
  /// This process's links of its own particles with wall `w` (the wall's order in walls()).
  [[nodiscard]] const WallLinkTable& wall_links(std::size_t w) const { return wall_states_.at(w); }
  /// Each wall where it is at time() (the loads' reference points and velocities).
  [[nodiscard]] const std::vector<WallShape>& walls_now() const noexcept { return walls_now_; }
  [[nodiscard]] const FlowSettings& settings() const noexcept { return settings_; }
  [[nodiscard]] double time() const noexcept { return time_; }
  [[nodiscard]] std::uint64_t step_count() const noexcept { return step_count_; }
  /// Largest gap (m) at which the pair model acts, as used for the neighbour cut-off.
  [[nodiscard]] double reach() const noexcept { return reach_; }
  [[nodiscard]] FlowStatistics statistics() const;
  /// Solid contacts plus bridges of each particle (slot order) in this process's pairs.
  [[nodiscard]] std::vector<std::uint32_t> coordination() const;
  /// The same for each own particle (slots [0, own_count())) over the whole run: in a
  /// decomposed run the pairs other processes hold count too. Collective there.
  [[nodiscard]] std::vector<std::uint32_t> own_coordination() const;
  [[nodiscard]] std::size_t dropped_states() const noexcept { return dropped_states_; }
  /// Particles whose same-step bridge formations asked for more liquid than they held (and were
  /// scaled down, list_pair_loop.hpp), summed over the steps of this object (not checkpointed).
  [[nodiscard]] std::uint64_t liquid_shortages() const noexcept { return scratch_.shortages; }
  /// m^3 net taken from each wall's film (wall order).
  [[nodiscard]] const std::vector<double>& wall_film_taken() const noexcept {
    return wall_film_taken_;
  }
  /// The forces of list pair k at the present state (N): its response as the next force
  /// evaluation would compute it from the present positions and velocities, on a copy of its
  /// history and films (the state is untouched). For frames: contact lines with the force split.
  struct PairForceParts {
    double contact = 0.0;     ///< solid normal (elastic and damping), repulsive positive
    double viscous = 0.0;     ///< lubrication, repulsive positive
    double capillary = 0.0;   ///< bridge, attractive negative
    double tangential = 0.0;  ///< |tangential| (friction and tangential lubrication)
  };
  /// The velocities, spins and films of every slot as their owners hold them now: a decomposed
  /// run's ghosts themselves hold the predicted motion and the films of the last evaluation's
  /// start, which a frame's piece must not show. Collective in a decomposed run.
  struct SlotMotion {
    std::vector<Vec3> velocity;
    std::vector<Vec3> angular_velocity;
    std::vector<double> film;
  };
  [[nodiscard]] SlotMotion current_motion() const;
  /// With `motion` (current_motion()), the pair's particles move and hold liquid as given there.
  [[nodiscard]] PairForceParts pair_force_parts(std::size_t k,
                                                const SlotMotion* motion = nullptr) const;
  /// Elastic (spring) part of the solid normal force of list pair k now, N; 0 without overlap.
  [[nodiscard]] double elastic_contact_force(std::size_t k) const;
  /// A bound on the elastic energy stored in the overlaps now (J): the sum of each overlap's
  /// spring force times its depth (the force grows with the depth), pairs and walls.
  [[nodiscard]] double stored_elastic_energy_bound() const;

  // Changes between the stages of a run (scenario/stage_change.hpp). Each keeps every pair
  // history, wall link and film it does not end, and the liquid balance exact.

  /// Adds a wall (after the others).
  void add_wall(const Wall& wall);
  /// Removes wall `index`: its bridges rupture as they do when a particle leaves the wall's
  /// reach (the particle's share back to its film, the rest to the wall's), its links end; the
  /// film it gave stays counted in wall_film_taken.
  void remove_wall(std::size_t index);
  /// Wall `index` moves with `motion` from time `since` on (continuous there).
  void change_wall_motion(std::size_t index, const WallMotion& motion, double since);
  void set_gravity(const Vec3& gravity) noexcept { settings_.gravity = gravity; }
  /// Another contact law and pair model with the same pair history (InputError otherwise: a
  /// history the new model does not keep would be lost); the list is rebuilt for its reach.
  void set_models(AnyContactLaw law, AnyPairModel model);
  /// Adds particles (ids continue; they start with gravity as their force) and rebuilds the
  /// list so that they are in it.
  void add_particles(std::span<const ParticleInit> particles);
  /// Removes the particles whose slot is marked; their films and bridges (to particles and to
  /// walls) leave the run, counted in removed_liquid. Returns how many were removed.
  std::size_t remove_particles(const std::vector<bool>& remove);
  /// Runs `change` (which adds or removes particles) on the whole run: on this engine where the
  /// run is undivided; for a decomposed run on the root's undivided engine of the whole state
  /// (whole_view), whose result every process then takes its region's part of. Returns the
  /// counts `change` returns, on every process. Collective; what `change` throws on the root is
  /// thrown on every process.
  std::vector<std::uint64_t> change_whole_run(
      const std::function<std::vector<std::uint64_t>(FlowSimulation& whole)>& change);

  /// The step count stored in a checkpoint file (read before the run's stages are set up for
  /// it); the same errors as load_checkpoint for a file that is not one.
  [[nodiscard]] static std::uint64_t checkpoint_step(const std::filesystem::path& file);

  /// Writes the complete state atomically; `tag` is stored with it (the scenario fingerprint).
  void save_checkpoint(const std::filesystem::path& file, const std::string& tag) const;
  /// Restores a state written by save_checkpoint for the same set-up; returns its tag. Throws
  /// InputError if the file is not a pendular checkpoint or does not fit this set-up.
  std::string load_checkpoint(const std::filesystem::path& file);
  /// The pair history the model keeps (its parts' declarations), as checkpoints record it.
  [[nodiscard]] HistoryLayout history_layout() const;

 private:
  /// What a checkpoint holds: this object's state, or, for a decomposed run, the whole run's
  /// gathered on the root (gather_whole_state), in the same format: a checkpoint does not
  /// depend on the process count that wrote it.
  struct WholeState {
    ParticleStore particles;  ///< every process's own particles, by id
    /// The pair histories only, each under the slots of its particles (lower id first); its
    /// build positions far away, so that the next step rebuilds the list for the candidates.
    VerletList list;
    std::vector<WallLinkTable> wall_states;
    std::vector<double> wall_film_taken;
    double retired_wall_film_taken = 0.0;
    double removed_liquid = 0.0;
    std::uint64_t dropped_states = 0;
  };
  struct CheckpointContent {
    const ParticleStore& particles;
    const VerletList& list;
    const std::vector<WallLinkTable>& wall_states;
    const std::vector<double>& wall_film_taken;
    double retired_wall_film_taken = 0.0;
    double removed_liquid = 0.0;
    std::uint64_t dropped_states = 0;
  };
  void write_checkpoint(CheckpointWriter&& w, const std::string& tag,
                        const CheckpointContent& c) const;
  /// The whole state on the root (an empty one elsewhere). Collective.
  [[nodiscard]] WholeState gather_whole_state() const;
  /// Takes the state a checkpoint holds (whole) as a decomposed run's: each process its
  /// region's particles, their histories and wall links.
  void distribute_whole_state(WholeState whole);
  /// This undivided engine's state dealt out to `size` processes: each its every size()-th
  /// particle with the histories where that particle has the lower id and its wall links, the
  /// root the liquid sums (change_whole_run).
  [[nodiscard]] std::vector<std::string> shares_of_processes(int size) const;
  /// A share of shares_of_processes as this process's part of the decomposed run; the
  /// particles then move to their regions.
  void take_share(const std::string& share);
  /// Takes the whole state as this undivided engine's (whole_view).
  void adopt_whole_state(WholeState whole);
  /// The root's undivided view of the decomposed engine `divided` holding `whole` (whole_view):
  /// its settings, model and walls with the gathered state. The view is read (frames, samples,
  /// checks) or changed and dealt out again, never stepped, so it skips the neighbour build and
  /// the force evaluation that a new run starts with; a change that needs the list rebuilds it.
  struct WholeViewOf {};
  FlowSimulation(WholeViewOf, const FlowSimulation& divided, WholeState whole);
  struct CreatedWallContact {
    std::size_t wall = 0;
    WallLinkKey key;
    WallContactState state;
  };
  void rebuild();
  // A decomposed domain (engine/flow_distributed.cpp).
  /// The first cut of the domain: each process keeps its region's particles of the full set.
  void distribute_initial();
  /// Particles to their regions' processes (a new cut where the cost is uneven), the ghosts
  /// anew, the list: the decomposed rebuild.
  void rebuild_decomposed();
  /// The same with the histories given (by id) instead of the list's.
  void rebuild_decomposed(std::vector<VerletList::IdHistory> histories);
  /// Sends each own particle k with destination[k] != this process there, with its pair
  /// histories (those it evaluates: where it has the lower id) and wall links; drops the
  /// ghosts. `histories` holds this process's histories by id, and keeps those that stay. Sends
  /// to every process where the regions are `new_regions`, else to the last halo's peers.
  void migrate(const std::vector<int>& destination, std::vector<VerletList::IdHistory>& histories,
               bool new_regions);
  /// The ghosts of the halo's routes, appended after the own particles.
  void create_ghosts();
  /// The ghosts' positions, predicted velocities and films from their owners.
  void update_ghosts();
  /// The ghosts' forces, torques, film changes and rebound jumps to their owners.
  void return_ghost_forces();
  void compute_forces_decomposed(bool closing_kick);
  /// compute_forces_decomposed's work, which that times.
  void compute_forces_of_region(bool closing_kick);
  /// Bridges formed in this evaluation that asked a particle for more than it holds, across
  /// processes (the one-process rule of neighbor/list_pair_loop.hpp).
  void resolve_shortages_decomposed();
  /// Sums the statistics of every process (`linked`: the pairs in contact or bridged).
  void sum_over_processes(FlowStatistics& s, std::size_t& linked) const;
  /// walls_now_ at the time time_.
  void place_walls();
  /// The wall's pair properties against each particle material.
  [[nodiscard]] std::vector<PairMaterial> wall_materials_of(const Wall& wall) const;
  void start_force_evaluation(std::size_t k) noexcept;
  /// The same with the kick factors h/m and h/I already computed.
  void start_force_evaluation(std::size_t k, double half_kick, double half_spin_kick) noexcept;
  /// The arrays of the step's vectorised passes (integrate/verlet_passes_simd.hpp).
  [[nodiscard]] VerletPassArrays verlet_pass_arrays() noexcept;
  /// The closing half kick of particles [first, last), whole blocks through the vectorised pass
  /// where `vectorised`.
  void close_step(std::size_t first, std::size_t last, const VerletPassArrays& arrays,
                  bool vectorised) noexcept;
  /// Wall forces, the closing half kick (with `closing_kick`) and the wall rebounds of the
  /// particles [first, last) on thread `thread`, once their pair forces are summed.
  template <class Model, ContactLaw Law>
  void finish_particles(std::size_t first, std::size_t last, std::size_t thread, const Model& model,
                        const Law& law, bool closing_kick, const VerletPassArrays& arrays,
                        bool vectorised);
  /// finish_particles over the own particles, block by block on the threads.
  void finish_own_particles(bool closing_kick);
  /// Pair and wall forces; with `closing_kick` also the step's second half kick.
  void compute_forces(bool closing_kick);
  /// Before a force evaluation that finishes particles [0, finished): the wall contacts'
  /// per-thread and per-block buffers emptied, the walls placed. Returns the finish blocks.
  std::size_t start_wall_evaluation(std::size_t finished);
  /// After it: the new wall contacts in the maps, the blocks' wall film sums, the ended links.
  void finish_wall_evaluation(std::size_t finish_blocks);
  /// Velocity and position jumps of one particle from wall rebounds (Davis impulses).
  struct WallJump {
    Vec3 velocity;
    Vec3 position;
    bool happened = false;  ///< a rebound fired (only then are the jumps applied)
  };
  template <class Model, ContactLaw Law>
  WallJump add_wall_forces(std::size_t k, const Model& model, const Law& law,
                           std::vector<CreatedWallContact>& created, std::span<double> taken,
                           std::span<WallLoad> loads);
  /// Where add_wall_forces is: one particle and one wall, and what its links add to.
  struct WallLinkSite {
    std::size_t particle = 0;
    std::size_t wall = 0;
    bool wet = true;  ///< the liquid acts on this wall
    WallLiquid& liquid;
    std::vector<CreatedWallContact>& created;
    WallLoad& load;
    WallJump& jump;
  };
  /// Each of the particle's contacts with the mesh, matched to its links by their normals.
  template <class Model, ContactLaw Law>
  void add_mesh_links(const WallLinkSite& site, const MeshWall& mesh, double reach,
                      const Model& model, const Law& law);
  /// One link's forces on the particle and the wall; `held` is its history, or null for a link
  /// that forms (it enters the table after the loop, if it acts).
  template <class Model, ContactLaw Law>
  void add_wall_link(const WallLinkSite& site, const WallContactGeometry& contact,
                     const WallLinkKey& key, WallContactState* held, const Model& model,
                     const Law& law);
  void end_wall_links();
  [[nodiscard]] double compute_reach() const;
  /// Sets wall_screens_ for this step's time (empty where some wall cannot be screened).
  void update_wall_screens();
  /// True unless the screens show that particle k is beyond the reach of every wall: then
  /// add_wall_forces would find nothing.
  [[nodiscard]] bool may_touch_a_wall(std::size_t k) const noexcept;
  /// True if the screens show every particle of [first, last) beyond the reach of every wall
  /// (most blocks of a bed: one pass instead of a call per particle).
  [[nodiscard]] bool beyond_every_wall(std::size_t first, std::size_t last) const noexcept;

  ParticleStore particles_;
  MaterialPairTable materials_;
  AnyContactLaw law_;
  AnyPairModel model_;
  std::vector<Wall> walls_;
  /// Each wall's shape at this force evaluation's time, evaluated at local time 0
  /// (walls/wall.hpp shape_at): one profile evaluation per wall and step, not per particle.
  std::vector<WallShape> walls_now_;
  std::vector<std::vector<PairMaterial>> wall_materials_;  ///< [wall][particle material]
  std::vector<WallLinkTable> wall_states_;
  FlowSettings settings_;
  VerletList list_;
  ListLoopScratch scratch_;
  std::vector<std::vector<CreatedWallContact>> created_;  ///< per thread, this evaluation
  std::vector<double> wall_taken_change_;                 ///< [finish block][wall], this evaluation
  std::vector<WallLoad> wall_load_change_;                ///< [finish block][wall], this evaluation
  std::vector<WallLoad> wall_loads_;                      ///< [wall], the last evaluation
  std::vector<Vec3> wall_reference_;  ///< [wall], load_reference_point at this evaluation
  /// [wall], for a mesh: the cosine of the largest angle by which a contact's normal may turn
  /// from its link's in one step and continue it (add_mesh_links).
  std::vector<double> mesh_link_continues_;
  /// Per thread, the particles of the block being finished that rebound off a wall.
  std::vector<std::vector<std::pair<std::size_t, WallJump>>> wall_jumps_;
  std::vector<double> wall_film_taken_;   ///< [wall], m^3
  double retired_wall_film_taken_ = 0.0;  ///< m^3 net taken by walls since removed
  double removed_liquid_ = 0.0;           ///< m^3 that left with deleted particles
  /// A plane wall (without a hole) as the finishing pass screens particles against it: the
  /// plane's point at this step's time and the model's wall reach per unit radius, so that the
  /// screen repeats add_wall_forces' own skip test (wall_gap_lower_bound against wall_reach) bit
  /// for bit, without its per-particle set-up, for the bed's many particles far from any wall.
  struct WallScreen {
    Vec3 point;
    Vec3 normal;
    double reach_per_radius = 0.0;
    /// A mesh wall (in walls_now_) is screened by its own lower bound, the distance to its
    /// bounding box: a triangulated floor under a bed as cheaply as a plane.
    const MeshWall* mesh = nullptr;
    /// m, the box of a mesh that has not turned, where it is: a block of particles clearly
    /// beyond it needs no turn into the mesh's frame (mesh_clearly_beyond's margin, 1e-9 of the
    /// squared reach, is far above the rounding of the two frames' coordinates).
    bool box_in_place = false;
    Vec3 box_lo;
    Vec3 box_hi;
  };
  std::vector<WallScreen> wall_screens_;
  std::vector<Vec3> velocity_estimate_;
  std::vector<Vec3> angular_velocity_estimate_;
  double reach_ = 0.0;
  std::unique_ptr<FlowDecomposition> decomposition_;
  bool wet_ = false;
  double time_ = 0.0;
  std::uint64_t step_count_ = 0;
  std::size_t dropped_states_ = 0;
};

}  // namespace pendular
