// The dry Hertz-Mindlin kernel's stages, written once in the lane operations of
// lane_ops_avx2.inc or lane_ops_avx512.inc (V, M, lanes, add, pick, gather, ...) and on the
// staged geometry of pair_stages.inc, which the includer has included just before, inside the
// same namespace. PENDULAR_LANES_INLINE and PENDULAR_LANES_TARGET carry that instruction set's
// target attribute (a function with vector code must carry it, so the stages cannot be one
// template for both sets).
//
// Every operation is the scalar path's, in its order (contact/hertz.hpp, contact/friction.hpp,
// contact/pair_geometry.hpp, force/pair_response.hpp), so the results are the same bits.

/// Stage 3: the laws, pair states and forces of the staged pairs from `first`; `count`
/// (1 .. lanes) of the lanes are real pairs.
PENDULAR_LANES_INLINE void force_lanes(const DryContactArrays& a, const StagedPairs& s,
                                       std::size_t first, std::size_t count,
                                       const LaneMaterial* uniform) {
  const V zero = zeros();
  const V3 normal = load(s.normal, first);
  const V overlap = load(s.overlap + first);
  const M contact = greater(overlap, zero);  // gap < 0
  const V contact_root = load(s.contact_root + first);
  const V contact_root_mass = load(s.contact_root_mass + first);
  const V approach_speed = load(s.approach_speed + first);
  const V3 sliding = load(s.sliding, first);
  const V lever_i = load(s.lever_i + first);
  const V lever_j = load(s.lever_j + first);

  LaneMaterial per_lane;
  if (uniform == nullptr) {
    const PairMaterial* m[lanes];
    for (std::size_t l = 0; l < lanes; ++l) {
      m[l] =
          &a.materials[a.material[s.i[first + l]] * a.material_count + a.material[s.j[first + l]]];
    }
    per_lane = lane_material(m);
  }
  const LaneMaterial& mat = uniform != nullptr ? *uniform : per_lane;

  // HertzContact::normal_force (DryModel: the contact force alone, 0 apart).
  const V spring_force = mul(mul(mat.normal_stiffness_scale, contact_root), overlap);
  const V damping_force = mul(mul(mat.hertz_damping_scale, contact_root_mass), approach_speed);
  const V normal_force = both(contact, add(spring_force, damping_force));
  const V normal_magnitude = magnitude(normal_force);

  // mindlin_tangential_force where friction > 0 and the solids overlap.
  const Vec3* spring_at[lanes];
  for (std::size_t l = 0; l < lanes; ++l)
    spring_at[l] = &a.state[s.slot[first + l]].tangential_spring;
  const V3 spring_old = gather(spring_at);
  const V3 spring_turned = sub(spring_old, scale(normal, dot(spring_old, normal)));
  const V3 spring = add(spring_turned, scale(sliding, broadcast(a.time_step)));
  const V stiffness = mul(mat.tangential_stiffness_scale, contact_root);
  const V3 elastic = scale(spring, negate(stiffness));
  const V limit = mul(mat.friction, normal_magnitude);
  const V squared = dot(elastic, elastic);
  const M slips = greater(squared, mul(limit, limit));
  const V tangential_damping = mul(mat.mindlin_damping_scale, contact_root_mass);
  V3 mindlin = sub(elastic, scale(sliding, tangential_damping));
  V3 spring_new = spring;
  if (lane_bits(slips) != 0) {  // the Coulomb branch's root and division only if used
    const V coulomb_scale = div(limit, root(squared));
    mindlin = pick(slips, mindlin, scale(elastic, coulomb_scale));
    spring_new = pick(slips, spring, scale(spring, coulomb_scale));
  }
  const M rubs = both_true(contact, greater(mat.friction, zero));
  // The response's tangential force starts at +0 and the Mindlin force is added to it.
  const V3 tangential = both(rubs, add(V3{zero, zero, zero}, mindlin));
  const V3 spring_kept = pick(rubs, spring_old, spring_new);

  // rolling_resistance_torque where mu_r > 0, the solids overlap and the spins differ.
  V3 rolling{zero, zero, zero};
  const M resists = both_true(contact, greater(mat.rolling_friction, zero));
  if (lane_bits(resists) != 0) {
    const V3 relative_spin =
        sub(gather(a.angular_velocity, s.i + first), gather(a.angular_velocity, s.j + first));
    const V spin = root(dot(relative_spin, relative_spin));
    const V rolling_scale = div(
        mul(mul(negate(mat.rolling_friction), normal_magnitude), load(s.effective_radius + first)),
        spin);
    const M rolls = both_true(resists, differs(spin, zero));
    rolling = both(rolls, scale(relative_spin, rolling_scale));
  }

  // pair_forces: the normal total is contact + viscous (0) + capillary (0).
  const V normal_total = add(add(normal_force, zero), zero);
  const V3 on_i = sub(tangential, scale(normal, normal_total));
  const V3 arm_cross_force = cross(normal, tangential);
  const V3 torque_i = add(scale(arm_cross_force, lever_i), rolling);
  const V3 torque_j = sub(scale(arm_cross_force, lever_j), rolling);

  alignas(64) double out[12][lanes];
  const V* parts[12] = {&on_i.x,     &on_i.y,        &on_i.z,        &torque_i.x,
                        &torque_i.y, &torque_i.z,    &torque_j.x,    &torque_j.y,
                        &torque_j.z, &spring_kept.x, &spring_kept.y, &spring_kept.z};
  for (std::size_t c = 0; c < 12; ++c) store(out[c], *parts[c]);
  const int touching = lane_bits(contact);

  // Pair states and the scatter, in pair order as the scalar loop.
  for (std::size_t l = 0; l < count; ++l) {
    PairState& state = a.state[s.slot[first + l]];
    const bool in_contact = ((touching >> l) & 1) != 0;
    if (!state.active && !in_contact) continue;
    if (in_contact) {
      state.active = true;
      state.in_contact = true;
      state.ever_touched = true;
      state.tangential_spring = {out[9][l], out[10][l], out[11][l]};
    } else {
      state = PairState{};  // DryModel: a pair apart has finished
    }
    const std::uint32_t i = s.i[first + l];
    const std::uint32_t j = s.j[first + l];
    const Vec3 f{out[0][l], out[1][l], out[2][l]};
    a.force[i] += f;
    a.force[j] -= f;
    a.torque[i] += Vec3{out[3][l], out[4][l], out[5][l]};
    a.torque[j] += Vec3{out[6][l], out[7][l], out[8][l]};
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
  for (std::size_t block_start = begin; block_start < end; block_start += block) {
    const std::size_t block_end = std::min(end, block_start + block);
    const std::size_t staged = filter_block(a, s, block_start, block_end);
    if (staged == 0) continue;
    for (std::size_t first = 0; first < staged; first += lanes) geometry_lanes(a, s, first);
    for (std::size_t first = 0; first < staged; first += lanes) {
      force_lanes(a, s, first, std::min(lanes, staged - first),
                  uniform ? &uniform_material : nullptr);
    }
  }
}
