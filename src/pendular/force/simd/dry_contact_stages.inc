// The dry Hertz-Mindlin kernel's stages, written once in the lane operations of
// lane_ops_avx2.inc or lane_ops_avx512.inc (V, M, lanes, add, pick, gather, ...) and on the
// staged geometry of pair_stages.inc, which the includer has included just before, inside the
// same namespace. PENDULAR_LANES_INLINE and PENDULAR_LANES_TARGET carry that instruction set's
// target attribute (a function with vector code must carry it, so the stages cannot be one
// template for both sets).
//
// Every operation is the scalar path's, in its order (contact/hertz.hpp, contact/friction.hpp,
// contact/pair_geometry.hpp, contact/pair_response.hpp), so the results are the same bits.

/// Stage 3: the laws, pair states and forces of the staged pairs from `first`; `count`
/// (1 .. lanes) of the lanes are real pairs.
PENDULAR_LANES_INLINE void force_lanes(const DryContactArrays& a, const StagedPairs& s,
                                       std::size_t first, std::size_t count,
                                       const LaneMaterial* uniform) {
  const V zero = zeros();
  const M contact = greater(load(s.overlap + first), zero);  // gap < 0
  // DryModel: the contact force alone (0 apart); the response's tangential force starts at +0
  // and the Mindlin force is added to it.
  const SolidContactLanes solid =
      solid_contact_lanes(a, s, first, lane_material(a, s, first, uniform), V3{zero, zero, zero});
  // pair_forces: the normal total is contact + viscous (0) + capillary (0).
  alignas(64) double out[12][lanes];
  store_pair_forces(s, first, add(add(solid.normal_force, zero), zero), solid.tangential,
                    solid.rolling, solid.spring_kept, out);
  const int touching = lane_bits(contact);

  // Pair states and the scatter, in pair order as the scalar loop. The arrays in locals and
  // the flag byte written last (a byte store may alias any memory: the compiler would reload
  // them after it), and only where it changes (most pairs' flags stay: no store to wait for).
  Vec3* const force = a.force;
  Vec3* const torque = a.torque;
  const std::size_t first_slot = a.first_slot;
  PairStateValues* const values = a.state_values;
  std::uint8_t* const flags = a.state_flags;
  for (std::size_t l = 0; l < count; ++l) {
    const std::size_t k = s.slot[first + l];
    const bool in_contact = ((touching >> l) & 1) != 0;
    const std::uint8_t old_flags = flags[k];
    if ((old_flags & pair_flag::active) == 0 && !in_contact) continue;
    if (in_contact) {
      values[k].tangential_spring = {out[9][l], out[10][l], out[11][l]};
    } else {
      values[k] = PairStateValues{};
    }
    const std::uint32_t i = s.i[first + l];
    const std::uint32_t j = s.j[first + l];
    const Vec3 f{out[0][l], out[1][l], out[2][l]};
    force[i - first_slot] += f;
    force[j - first_slot] -= f;
    torque[i - first_slot] += Vec3{out[3][l], out[4][l], out[5][l]};
    torque[j - first_slot] += Vec3{out[6][l], out[7][l], out[8][l]};
    // In contact the pair holds history; apart it has finished (DryModel), and holds none.
    const std::uint8_t updated =
        in_contact ? static_cast<std::uint8_t>(old_flags | pair_flag::active |
                                               pair_flag::in_contact | pair_flag::ever_touched)
                   : std::uint8_t{0};
    if (updated != old_flags) flags[k] = updated;
  }
}

/// The forces of list pairs [begin, end), in blocks: filter, geometry, laws.
PENDULAR_LANES_TARGET void accumulate_pairs(const DryContactArrays& a, std::size_t begin,
                                            std::size_t end) noexcept {
  LaneMaterial uniform_material;
  const bool uniform = a.material_count == 1;
  if (uniform) uniform_material = lane_material(a.materials);
  StagedPairs staged_pairs;
  StagedPairs& s = staged_pairs;
  std::uint32_t lower_slot = lower_slot_of_pair(a.first_pair, a.particle_count, begin);
  for (std::size_t block_start = begin; block_start < end; block_start += block) {
    const std::size_t block_end = std::min(end, block_start + block);
    const std::size_t staged = filter_block(a, s, block_start, block_end, lower_slot);
    if (staged == 0) continue;
    for (std::size_t first = 0; first < staged; first += lanes) geometry_lanes(a, s, first);
    for (std::size_t first = 0; first < staged; first += lanes) {
      force_lanes(a, s, first, std::min(lanes, staged - first),
                  uniform ? &uniform_material : nullptr);
    }
  }
}
