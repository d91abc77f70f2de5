#pragma once
// The many-particle pair loop over the Verlet list, threaded with OpenMP. Pairs are split
// statically between threads; thread t adds its forces, torques and film changes to its own
// buffers (thread 0 to the particle store), and the buffers are summed per particle in thread
// order afterwards. No two threads write the same memory, and for a fixed thread count the
// summation order is fixed, so runs (and restarts) are reproducible bit for bit; between thread
// counts the sums differ by round-off only. Films are read as they were at the start of the
// evaluation (no thread sees another's transfers of the same step); Davis rebounds are collected
// and applied after the loop in pair order.
//
// Liquid shortage: several bridges of one particle may form in the same step, each taking its
// share of the film as it was at the start, so together they can ask for more than the particle
// holds. Formations are counted per thread and marked in their pair state; where a particle's
// requests exceed what it holds (its starting film plus what bridges rupturing in the same step
// return to it), every forming bridge's share from that particle is scaled by available/requested,
// in pair order, the last share taking the exact remainder, and the film ends at exactly 0. This
// runs serially before the per-particle summation (and `finish`), only in steps with two or more
// formations, and stores the formations only of particles that are short.
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "pendular/contact/contact_law.hpp"
#include "pendular/contact/hertz.hpp"
#include "pendular/contact/material.hpp"
#include "pendular/core/particle_store.hpp"
#include "pendular/force/dry_contact_simd.hpp"
#include "pendular/force/list_pair_evaluation.hpp"
#include "pendular/force/nase_contact_simd.hpp"
#include "pendular/liquid/dry_model.hpp"
#include "pendular/liquid/nase_models.hpp"
#include "pendular/neighbor/verlet_list.hpp"

namespace pendular {

/// Pair and particle counts from which the loops run on several threads.
inline constexpr std::size_t parallel_pair_threshold = 4096;
inline constexpr std::size_t parallel_particle_threshold = 8192;
/// Pairs whose geometry is computed ahead of their force laws (see the loop).
inline constexpr std::size_t pair_block = 16;
/// Most particles per call of the loop's `finish`.
inline constexpr std::size_t finish_block = 64;

/// Per-thread accumulators of the threads other than the first. Zero between evaluations: the
/// summation after the pairs empties them as it reads them.
struct ThreadAccumulators {
  std::vector<Vec3> force;
  std::vector<Vec3> torque;
  std::vector<double> liquid;  ///< film changes (m^3)
};

/// A bridge formed in the loop: what it took from each film (the exact amounts the film-change
/// buffers received, negated), rebuilt for the shortage check.
struct PendingFormation {
  std::size_t pair = 0;  ///< list index, for a fixed resolution order
  std::uint32_t i = 0;
  std::uint32_t j = 0;
  double from_i = 0.0;
  double from_j = 0.0;
};

/// A film's share in a new bridge as the film-change buffer received it (negated): the film
/// minus the film after form_bridge, which is not always the share itself in floating point.
[[nodiscard]] inline double taken_from_film(double film, double share) noexcept {
  return film - (film - share);
}

struct ListLoopScratch {
  std::vector<ThreadAccumulators> threads;            ///< index t - 1 for thread t >= 1
  std::vector<double> liquid;                         ///< thread 0's film changes (zero between)
  std::vector<std::vector<PendingImpulse>> impulses;  ///< per thread
  std::vector<std::size_t> formed;                    ///< bridges formed, per thread
  std::vector<PendingFormation> formations;  ///< of particles short of liquid, in pair order
  /// (particle, formation in pair order, side 0 = i / 1 = j), for the shortage check.
  std::vector<std::tuple<std::uint32_t, std::size_t, int>> requests;
  std::vector<bool> short_of_liquid;  ///< per particle, for the shortage check
  std::uint64_t shortages = 0;  ///< particles whose bridges were scaled down, all steps so far
};

/// Caps every particle's bridge formations of this evaluation at what it holds (see the file
/// comment). `film` holds the films at the start of the evaluation; the film changes are in
/// `scratch.liquid` and the per-thread buffers; `shares(k)` gives the two films' shares in the
/// bridge formed at list slot k (they depend on the films at the start and the radii only).
/// Nothing is stored for a step without a particle short of liquid, the usual case: the
/// formations are found again, by their `bridge_formed_now` mark, only where one is short.
/// Serial; deterministic for a fixed thread count.
template <class Shares>
void resolve_liquid_shortages(const std::vector<double>& film, VerletList& list,
                              ListLoopScratch& scratch, Shares&& shares) {
  const auto film_change = [&](std::size_t q) {
    double change = scratch.liquid[q];
    for (const ThreadAccumulators& acc : scratch.threads) change += acc.liquid[q];
    return change;
  };
  std::vector<bool>& short_of_liquid = scratch.short_of_liquid;  // reused: no allocation per step
  short_of_liquid.assign(film.size(), false);
  bool any_short = false;
  for (std::size_t q = 0; q < film.size(); ++q) {
    if (film[q] + film_change(q) < 0.0) short_of_liquid[q] = any_short = true;
  }
  if (!any_short) return;
  auto& formations = scratch.formations;
  formations.clear();
  for (std::size_t k = 0; k < list.pair_count(); ++k) {
    const std::uint32_t i = list.first(k);
    const std::uint32_t j = list.second(k);
    if (!list.state(k).bridge_formed_now || !(short_of_liquid[i] || short_of_liquid[j])) continue;
    const auto [share_i, share_j] = shares(k);
    formations.push_back(
        {k, i, j, taken_from_film(film[i], share_i), taken_from_film(film[j], share_j)});
  }
  auto& requests = scratch.requests;
  requests.clear();
  for (std::size_t k = 0; k < formations.size(); ++k) {
    requests.emplace_back(formations[k].i, k, 0);
    requests.emplace_back(formations[k].j, k, 1);
  }
  std::sort(requests.begin(), requests.end());
  std::vector<bool> changed(formations.size(), false);
  for (std::size_t a = 0; a < requests.size();) {
    const std::uint32_t q = std::get<0>(requests[a]);
    std::size_t b = a + 1;
    while (b < requests.size() && std::get<0>(requests[b]) == q) ++b;
    // One formation takes at most the starting film (f <= 1, the easo cap is below half of it).
    if (b - a >= 2) {
      const double change = film_change(q);
      if (film[q] + change < 0.0) {
        double requested = 0.0;
        for (std::size_t r = a; r < b; ++r) {
          const PendingFormation& f = formations[std::get<1>(requests[r])];
          requested += std::get<2>(requests[r]) == 0 ? f.from_i : f.from_j;
        }
        const double available = std::max(0.0, film[q] + change + requested);
        const double scale = available / requested;
        double given = 0.0;
        for (std::size_t r = a; r < b; ++r) {
          PendingFormation& f = formations[std::get<1>(requests[r])];
          double& share = std::get<2>(requests[r]) == 0 ? f.from_i : f.from_j;
          share = r + 1 < b ? share * scale : std::max(0.0, available - given);
          given += share;
          changed[std::get<1>(requests[r])] = true;
        }
        // The buffers then sum to exactly -film: the film ends at 0, never below.
        scratch.liquid[q] = -film[q];
        for (ThreadAccumulators& acc : scratch.threads) acc.liquid[q] = 0.0;
        ++scratch.shortages;
      }
    }
    a = b;
  }
  for (std::size_t k = 0; k < formations.size(); ++k) {
    if (changed[k])
      set_bridge_volume(list.state(formations[k].pair),
                        formations[k].from_i + formations[k].from_j);
  }
}

/// Adds every candidate pair's forces to the store. `reach` is the gap beyond which a pair
/// without history is skipped without computing its geometry. `finish(first, last, t)` runs on
/// thread t for the particles [first, last), at most finish_block of them, once all pair forces
/// on them are summed (walls, the closing half kick: one pass over the particles instead of
/// three); every particle is in exactly one call.
template <class Model, ContactLaw Law, class Finish>
void accumulate_list_pair_forces(const Model& model, const Law& law, ParticleStore& p,
                                 const std::vector<Vec3>& velocity,
                                 const std::vector<Vec3>& angular_velocity, VerletList& list,
                                 const MaterialPairTable& materials, double dt, double reach,
                                 bool wet, int thread_count, ListLoopScratch& scratch,
                                 Finish&& finish) {
  const std::size_t n = p.size();
  const std::size_t pairs = list.pair_count();
  // An easo pair without history starts to interact only at contact: a gap of 0 is its reach
  // (the list's reach still covers its bridges, which persist beyond contact). The filter then
  // skips the pairs apart before their geometry, as the dry model's.
  if constexpr (std::is_same_v<Model, EasoModel>) reach = 0.0;
  // Below a few thousand pairs or particles a thread team costs more than it saves.
  const int team = pairs >= parallel_pair_threshold || n >= parallel_particle_threshold
                       ? std::max(1, thread_count)
                       : 1;
  scratch.threads.resize(static_cast<std::size_t>(team - 1));
  scratch.impulses.resize(static_cast<std::size_t>(team));
  scratch.formed.assign(static_cast<std::size_t>(team), 0);
  // The buffers are zero between evaluations (the summation below empties them as it reads
  // them), so only a new size clears them: no pass over n particles before the pairs.
  if (wet && scratch.liquid.size() != n) scratch.liquid.assign(n, 0.0);
  // Hertz pairs of the dry, easo and washino models take the vectorised kernels where the
  // processor has them; they give the same bits as the loop below (dry_contact_simd.hpp,
  // nase_contact_simd.hpp).
  bool vectorised = false;
  constexpr bool nase_model =
      std::is_same_v<Model, EasoModel> || std::is_same_v<Model, WashinoModel>;
  if constexpr ((std::is_same_v<Model, DryModel> || nase_model) &&
                std::is_same_v<Law, HertzContact>) {
    vectorised = dry_contact_simd_available();
  }

#pragma omp parallel num_threads(team)
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    Vec3* force = p.force.data();
    Vec3* torque = p.torque.data();
    double* liquid_change = wet ? scratch.liquid.data() : nullptr;
    if (t > 0) {
      ThreadAccumulators& acc = scratch.threads[t - 1];
      if (acc.force.size() != n) {
        acc.force.assign(n, Vec3{});
        acc.torque.assign(n, Vec3{});
      }
      if (wet && acc.liquid.size() != n) acc.liquid.assign(n, 0.0);
      force = acc.force.data();
      torque = acc.torque.data();
      liquid_change = wet ? acc.liquid.data() : nullptr;
    }
    std::vector<PendingImpulse>& impulses = scratch.impulses[t];
    impulses.clear();
    const ListPairSinks sinks{force, torque, liquid_change, &scratch.formed[t], &impulses};

    // Thread t takes one contiguous range of pairs, increasing with t: the rebound and
    // formation lists then hold their pairs in list order.
    const auto team_size = static_cast<std::size_t>(team);
    const std::size_t begin = pairs * t / team_size;
    const std::size_t end = pairs * (t + 1) / team_size;
    if (vectorised) {
      const auto& arrays = list.snapshot();
      const DryContactArrays contact{p.position.data(),
                                     velocity.data(),
                                     angular_velocity.data(),
                                     p.radius.data(),
                                     p.mass.data(),
                                     p.material.data(),
                                     arrays.pair_i.data(),
                                     arrays.pair_j.data(),
                                     arrays.pair_shift.data(),
                                     arrays.shifts.data(),
                                     pairs > 0 ? &list.state(0) : nullptr,
                                     &materials.of(0, 0),
                                     materials.material_count(),
                                     dt,
                                     reach,
                                     force,
                                     torque};
      if constexpr (nase_model) {
        accumulate_nase_hertz_pairs_simd(
            model, WetContactArrays{contact, p.liquid_volume.data(), liquid_change, sinks.formed},
            begin, end);
      } else {
        accumulate_dry_hertz_pairs_simd(contact, begin, end);
      }
    }
    std::array<PairGeometry, pair_block> geometry;
    std::array<std::size_t, pair_block> slot{};
    // The scalar blocks start at `end` (none) where the kernel has done the thread's pairs.
    for (std::size_t block_start = vectorised ? end : begin; block_start < end;
         block_start += pair_block) {
      const std::size_t block_end = std::min(end, block_start + pair_block);
      // Stage 1, the geometry of every pair that may interact. Each pair's square roots and
      // division form a long dependency chain; in a loop of its own the processor overlaps the
      // chains of consecutive pairs instead of waiting for each before the force laws.
      std::size_t staged = 0;
      for (std::size_t k = block_start; k < block_end; ++k) {
        const std::uint32_t i = list.first(k);
        const std::uint32_t j = list.second(k);
        const Vec3 d = p.position[j] + list.shift(k) - p.position[i];
        const double squared = dot(d, d);
        const double radius_sum = p.radius[i] + p.radius[j];
        if (!list.state(k).active && squared >= (radius_sum + reach) * (radius_sum + reach))
          continue;
        PairGeometry& g = geometry[staged];
        fill_pair_geometry(g, d, velocity[i], velocity[j], p.radius[i], p.radius[j], p.mass[i],
                           p.mass[j]);
        add_spin_sliding(g, angular_velocity[i], angular_velocity[j]);
        slot[staged++] = k;
      }
      // Stage 2, the pair model and the forces, in pair order.
      for (std::size_t a = 0; a < staged; ++a) {
        const std::size_t k = slot[a];
        const std::uint32_t i = list.first(k);
        const std::uint32_t j = list.second(k);
        evaluate_list_pair(model, law, geometry[a], k, i, j, list.state(k), p.liquid_volume.data(),
                           materials.of(p.material[i], p.material[j]),
                           angular_velocity[i] - angular_velocity[j], dt, sinks);
      }
    }
#pragma omp barrier

    // Shortages are possible only where one particle has two formations; every thread sees the
    // same counts after the loop's barrier, so all or none enter the single.
    if constexpr (requires(const PairGeometry& g) { model.candidate_share_i(g, 0.0); }) {
      std::size_t formed_in_all = 0;
      for (const std::size_t count : scratch.formed) formed_in_all += count;
      if (wet && formed_in_all >= 2) {
#pragma omp single
        resolve_liquid_shortages(p.liquid_volume, list, scratch, [&](std::size_t k) {
          // The shares of the loop's evaluation: the films at its start and the radii.
          const std::uint32_t i = list.first(k);
          const std::uint32_t j = list.second(k);
          PairGeometry radii;
          radii.radius_i = p.radius[i];
          radii.radius_j = p.radius[j];
          return std::pair{model.candidate_share_i(radii, p.liquid_volume[i]),
                           model.candidate_share_j(radii, p.liquid_volume[j])};
        });
      }
    }

    // Sum the other threads' buffers into the store, particle by particle in thread order,
    // leaving them zero for the next evaluation, and finish the particles a block at a time;
    // thread t takes one contiguous range.
    const std::size_t finish_begin = n * t / team_size;
    const std::size_t finish_end = n * (t + 1) / team_size;
    for (std::size_t first = finish_begin; first < finish_end; first += finish_block) {
      const std::size_t last = std::min(finish_end, first + finish_block);
      for (std::size_t q = first; q < last; ++q) {
        for (ThreadAccumulators& acc : scratch.threads) {
          p.force[q] += acc.force[q];
          p.torque[q] += acc.torque[q];
          acc.force[q] = {};
          acc.torque[q] = {};
        }
        if (wet) {
          double change = scratch.liquid[q];
          scratch.liquid[q] = 0.0;
          for (ThreadAccumulators& acc : scratch.threads) {
            change += acc.liquid[q];
            acc.liquid[q] = 0.0;
          }
          p.liquid_volume[q] += change;
        }
      }
      finish(first, last, t);
    }
  }

  // Rebounds in pair order (threads hold contiguous, increasing ranges of pairs). They change
  // velocities after `finish`: an impulse is a jump, not a force of the step.
  for (const std::vector<PendingImpulse>& list_of_thread : scratch.impulses) {
    for (const PendingImpulse& e : list_of_thread) {
      const Vec3 dv_i = e.normal * (-e.impulse * p.inverse_mass[e.i]);
      const Vec3 dv_j = e.normal * (e.impulse * p.inverse_mass[e.j]);
      p.velocity[e.i] += dv_i;
      p.velocity[e.j] += dv_j;
      p.position[e.i] += dv_i * e.lead_time;
      p.position[e.j] += dv_j * e.lead_time;
    }
  }
}

}  // namespace pendular
