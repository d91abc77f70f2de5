// The stages that the contact kernels share, written once in the lane operations of
// lane_ops_avx2.inc or lane_ops_avx512.inc (V, M, lanes, add, pick, gather, ...) and the laws
// (contact/contact_laws.inc), which the includer has included just before, inside the same
// namespace: the filter of a block of list pairs, the staged pairs and their geometry, the solid
// contact (Hertz, Mindlin, rolling) and the pair forces. PENDULAR_LANES_INLINE carries that
// instruction set's target attribute.
//
// The laws are the scalar path's own source; every other operation is the scalar path's, in its
// order (contact/pair_geometry.hpp, force/pair_kernel.hpp), so the results are the same bits.

/// Pairs filtered per block before the vector stages: long enough that the stages' vector loads
/// find the filter's scalar stores already written back.
constexpr std::size_t block = 64;

/// The pairs that passed the block's filter and then their geometry, structure of arrays;
/// padded to whole vectors.
constexpr std::size_t staged_size = block + lanes;

/// One staged vector quantity, component arrays side by side.
struct StagedVec3 {
  alignas(64) double x[staged_size];
  alignas(64) double y[staged_size];
  alignas(64) double z[staged_size];

  void set(std::size_t k, const Vec3& v) noexcept {
    x[k] = v.x;
    y[k] = v.y;
    z[k] = v.z;
  }
  [[nodiscard]] Vec3 at(std::size_t k) const noexcept { return {x[k], y[k], z[k]}; }
};

PENDULAR_LANES_INLINE V3 load(const StagedVec3& v, std::size_t first) {
  return {load(v.x + first), load(v.y + first), load(v.z + first)};
}
PENDULAR_LANES_INLINE void store(StagedVec3& v, std::size_t first, const V3& value) {
  store(v.x + first, value.x);
  store(v.y + first, value.y);
  store(v.z + first, value.z);
}

struct StagedPairs {
  static constexpr std::size_t size = staged_size;
  StagedVec3 separation;  ///< x_j + shift - x_i
  std::uint32_t i[size];  ///< particle slots
  std::uint32_t j[size];
  std::size_t slot[size];  ///< list index
  // PairGeometry's fields that the laws read.
  StagedVec3 normal;
  alignas(64) double overlap[size];  ///< -gap
  alignas(64) double contact_root[size];
  alignas(64) double contact_root_mass[size];
  alignas(64) double approach_speed[size];
  StagedVec3 sliding;
  alignas(64) double lever_i[size];
  alignas(64) double lever_j[size];
  alignas(64) double effective_radius[size];
  alignas(64) double radius_sum[size];  ///< r_i + r_j, staged for the wet kernel's rupture cut
  alignas(8) std::uint8_t flags[size];  ///< the pair's flags, staged for the wet kernel
};

/// Material constants of the lanes' pairs, as the scalar laws combine them.
struct LaneMaterial {
  V normal_stiffness_scale;      ///< 4/3 E*
  V tangential_stiffness_scale;  ///< 8 G*
  V friction, rolling_friction, hertz_damping_scale, mindlin_damping_scale;
};

PENDULAR_LANES_INLINE LaneMaterial lane_material(const PairMaterial* m) {
  // The scalar laws evaluate 4.0 / 3.0 * E* * root and 8.0 * G* * root left to right.
  return {broadcast(4.0 / 3.0 * m->effective_modulus),
          broadcast(8.0 * m->effective_shear_modulus),
          broadcast(m->friction),
          broadcast(m->rolling_friction),
          broadcast(m->hertz_damping_scale),
          broadcast(m->mindlin_damping_scale)};
}

PENDULAR_LANES_INLINE LaneMaterial lane_material(const PairMaterial* const* m) {
  return {mul(broadcast(4.0 / 3.0), gather(m, &PairMaterial::effective_modulus)),
          mul(broadcast(8.0), gather(m, &PairMaterial::effective_shear_modulus)),
          gather(m, &PairMaterial::friction),
          gather(m, &PairMaterial::rolling_friction),
          gather(m, &PairMaterial::hertz_damping_scale),
          gather(m, &PairMaterial::mindlin_damping_scale)};
}

/// Whether the stages also stage what only the wet kernel reads: the filter the pairs' flags,
/// geometry_lanes r_i + r_j.
enum class WetStages : bool { no, yes };

/// Stage 2 (after the filter): fill_pair_geometry and add_spin_sliding (contact/contact_laws.inc)
/// of the staged pairs from `first`. The geometries of a block are computed before any force law:
/// their square-root chains are independent, so the processor overlaps them instead of waiting for
/// each.
template <WetStages Wet = WetStages::no>
PENDULAR_LANES_INLINE void geometry_lanes(const DryContactArrays& a, StagedPairs& s,
                                          std::size_t first) {
  const V r_i = gather(a.radius, s.i + first);
  const V r_j = gather(a.radius, s.j + first);
  PairGeometryLanes g;
  fill_pair_geometry(g, load(s.separation, first), gather(a.velocity, s.i + first),
                     gather(a.velocity, s.j + first), r_i, r_j, gather(a.mass, s.i + first),
                     gather(a.mass, s.j + first));
  add_spin_sliding(g, gather(a.angular_velocity, s.i + first),
                   gather(a.angular_velocity, s.j + first));
  store(s.normal, first, g.normal);
  store(s.overlap + first, negate(g.gap));
  store(s.contact_root + first, g.contact_root);
  store(s.contact_root_mass + first, g.contact_root_mass);
  store(s.approach_speed + first, g.approach_speed);
  store(s.sliding, first, g.tangential_velocity);
  store(s.lever_i + first, g.lever_arm_i);
  store(s.lever_j + first, g.lever_arm_j);
  store(s.effective_radius + first, g.effective_radius);
  if constexpr (Wet == WetStages::yes) store(s.radius_sum + first, add(r_i, r_j));
}

/// The lanes' material constants: the shared ones, or each lane's pair of materials.
PENDULAR_LANES_INLINE LaneMaterial lane_material(const DryContactArrays& a, const StagedPairs& s,
                                                 std::size_t first, const LaneMaterial* uniform) {
  if (uniform != nullptr) return *uniform;
  const PairMaterial* m[lanes];
  for (std::size_t l = 0; l < lanes; ++l) {
    m[l] = &a.materials[a.material[s.i[first + l]] * a.material_count + a.material[s.j[first + l]]];
  }
  return lane_material(m);
}

/// What the solid contact of the lanes gives (contact/hertz.hpp, contact/friction.hpp).
struct SolidContactLanes {
  V normal_force;  ///< HertzContact::normal_force, +0 apart
  V3 tangential;   ///< the response's tangential force, plus Mindlin's where it acts
  V3 spring_kept;  ///< the Mindlin spring after the step (the old one where no friction acts)
  V3 rolling;      ///< rolling_resistance_torque, +0 where it does not act
};

/// evaluate_pair's solid part for the staged pairs from `first`: the Hertz force, the Mindlin
/// force added to `response_tangential` where friction > 0 and the solids overlap, and the
/// rolling torque where mu_r > 0, the solids overlap and the spins differ.
PENDULAR_LANES_INLINE SolidContactLanes solid_contact_lanes(const DryContactArrays& a,
                                                            const StagedPairs& s, std::size_t first,
                                                            const LaneMaterial& mat,
                                                            const V3& response_tangential) {
  const V zero = zeros();
  const V3 normal = load(s.normal, first);
  const V overlap = load(s.overlap + first);
  const M contact = greater(overlap, zero);  // gap < 0
  const V contact_root = load(s.contact_root + first);
  const V contact_root_mass = load(s.contact_root_mass + first);
  const V approach_speed = load(s.approach_speed + first);
  const V3 sliding = load(s.sliding, first);
  SolidContactLanes out;

  out.normal_force =
      both(contact,
           add(hertz_spring_force(mat.normal_stiffness_scale, contact_root, overlap),
               hertz_damping_force(mat.hertz_damping_scale, contact_root_mass, approach_speed)));

  const Vec3* spring_at[lanes];
  for (std::size_t l = 0; l < lanes; ++l)
    spring_at[l] = &a.state_values[s.slot[first + l]].tangential_spring;
  const V3 spring_old = gather(spring_at);
  const MindlinLanes mindlin = mindlin_force(
      spring_old, normal, sliding, broadcast(a.time_step), mat.tangential_stiffness_scale,
      contact_root, mat.friction, out.normal_force, mat.mindlin_damping_scale, contact_root_mass);
  const M rubs = both_true(contact, greater(mat.friction, zero));
  out.tangential = pick(rubs, response_tangential, add(response_tangential, mindlin.force));
  out.spring_kept = pick(rubs, spring_old, mindlin.spring);

  out.rolling = V3{zero, zero, zero};
  const M resists = both_true(contact, greater(mat.rolling_friction, zero));
  if (lane_bits(resists) != 0) {
    const V3 relative_spin =
        sub(gather(a.angular_velocity, s.i + first), gather(a.angular_velocity, s.j + first));
    out.rolling =
        both(resists, rolling_resistance(relative_spin, mat.rolling_friction, out.normal_force,
                                         load(s.effective_radius + first)));
  }
  return out;
}

/// pair_forces of the staged pairs from `first` with the given normal total (contact + viscous +
/// capillary): out[0..2] the force on i, out[3..5] and out[6..8] the torques on i and j, and
/// out[9..11] `spring`, the spring each pair keeps.
PENDULAR_LANES_INLINE void store_pair_forces(const StagedPairs& s, std::size_t first,
                                             V normal_total, const V3& tangential,
                                             const V3& rolling, const V3& spring,
                                             double (&out)[12][lanes]) {
  const PairForces f = pair_forces_of(load(s.normal, first), normal_total, tangential, rolling,
                                      load(s.lever_i + first), load(s.lever_j + first));
  const V3& on_i = f.on_i;
  const V3& torque_i = f.torque_i;
  const V3& torque_j = f.torque_j;
  const V* parts[12] = {&on_i.x,     &on_i.y,     &on_i.z,     &torque_i.x,
                        &torque_i.y, &torque_i.z, &torque_j.x, &torque_j.y,
                        &torque_j.z, &spring.x,   &spring.y,   &spring.z};
  for (std::size_t c = 0; c < 12; ++c) store(out[c], *parts[c]);
}

/// Stage 1, the scalar loop's filter unchanged, for list pairs [block_start, block_end): a pair
/// without history is skipped when its centres are farther apart than the radii plus the reach.
/// Returns the pairs staged; the stage is padded to whole vectors with copies of the last pair,
/// whose lanes are computed and never stored. `lower` is the lower slot of pair block_start on
/// entry, of pair block_end - 1 on return (the pairs are grouped by it, VerletList::first_pair).
template <WetStages Wet = WetStages::no>
PENDULAR_LANES_INLINE std::size_t filter_block(const DryContactArrays& a, StagedPairs& s,
                                               std::size_t block_start, std::size_t block_end,
                                               std::uint32_t& lower) {
  std::size_t staged = 0;
  const std::uint8_t* const flags = a.state_flags;
  const double reach = a.reach;
  for (std::size_t k = block_start; k < block_end; ++k) {
    // The filter reads only the flags; the geometry stage then needs the values of the pairs
    // it keeps, soon and in a dependency chain.
    __builtin_prefetch(a.state_values + k);
    lower = advance_lower_slot(a.first_pair, lower, k);
    const std::uint32_t i = lower;
    const std::uint32_t code = a.pair_code[k];
    const std::uint32_t j = code & pair_slot_mask;
    const Vec3 d = a.position[j] + a.shifts[code >> pair_slot_bits] - a.position[i];
    const double squared = pendular::dot(d, d);
    const double radius_sum = a.radius[i] + a.radius[j];
    // Written always and kept or overwritten: a quarter of a bed's candidates fail the test in
    // no pattern, and a branch on it would be mispredicted for many of them.
    s.separation.set(staged, d);
    s.i[staged] = i;
    s.j[staged] = j;
    s.slot[staged] = k;
    if constexpr (Wet == WetStages::yes) s.flags[staged] = flags[k];
    const bool keep = (flags[k] & pair_flag::active) != 0 ||
                      squared < (radius_sum + reach) * (radius_sum + reach);
    staged += keep ? 1 : 0;
  }
  if (staged == 0) return 0;
  for (std::size_t q = staged; q % lanes != 0; ++q) {
    s.separation.set(q, s.separation.at(staged - 1));
    s.i[q] = s.i[staged - 1];
    s.j[q] = s.j[staged - 1];
    s.slot[q] = s.slot[staged - 1];
    if constexpr (Wet == WetStages::yes) s.flags[q] = s.flags[staged - 1];
  }
  return staged;
}
