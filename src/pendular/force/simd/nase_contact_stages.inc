// The easo/washino kernel's stages (their parts, with tangential lubrication or none, with the
// Hertz law, Mindlin friction and rolling resistance), written in the lane operations of
// lane_ops_avx2.inc or lane_ops_avx512.inc and on the staged geometry of pair_stages.inc, which the
// includer has included just before, inside the same namespace. PENDULAR_LANES_INLINE and
// PENDULAR_LANES_TARGET carry that instruction set's target attribute.
//
// The lanes take the common path of a wet bed: a pair without history out of range (skipped),
// and a bridge that neither forms nor ruptures in this step (add_bridge_forces, the Hertz
// contact and friction). A lane off that path (a bridge forming or rupturing, a contact without a
// bridge, a capillary term not yet cached, a gap of exactly 0) runs evaluate_list_pair, the
// scalar loop's own code, at its place in pair order. The transcendental functions of the path
// (the capillary laws apart other than Rabinovich's, whose sine and cosine are a series; the
// logarithm of the tangential damping) are libm's, called lane by lane, as a vector version
// would round differently. The laws are the scalar path's own source (contact/contact_laws.inc,
// liquid/liquid_laws.inc); what is here is the staging, the choice of lanes and the scatter, in
// the scalar loop's order (liquid/nase_models.hpp, force/list_pair_evaluation.hpp), so the
// results are the same bits.

/// The model's constants as the lanes use them; each is the value the scalar expression
/// computes before its first per-pair operand.
struct NaseLaneConstants {
  V min_separation_ratio;          ///< S_min
  V rupture_cut_scale;             ///< S_max - 1
  V rupture_cube_scale;            ///< (1 + theta/2)^3
  V bridge_volume_fraction;        ///< washino: f
  V six_pi_viscosity;              ///< 6 pi mu
  V inverse_min_separation_ratio;  ///< 1 / S_min
  V floor_shape;                   ///< the tangential damping's shape at the floor
  V surface_tension;
  V min_active_volume;
  ContactAngleLanes angle;  ///< Rabinovich's filling term
  bool capillary = true;
  bool rabinovich = false;         ///< Rabinovich's overlap branch, else the cached gap-0 force
  bool forms_on_approach = false;  ///< washino's bridge: within the rupture distance
  bool tangential = true;          ///< tangential lubrication, else none
};

PENDULAR_LANES_INLINE NaseLaneConstants nase_lane_constants(const NaseKernelParameters& p) {
  const double s = 1.0 + 0.5 * p.liquid.contact_angle;
  NaseLaneConstants c;
  c.min_separation_ratio = broadcast(p.min_separation_ratio);
  c.rupture_cut_scale = broadcast(p.max_separation_ratio - 1.0);
  c.rupture_cube_scale = broadcast(s * s * s);
  c.bridge_volume_fraction = broadcast(p.bridge_volume_fraction);
  c.six_pi_viscosity = broadcast(6.0 * pi * p.liquid.viscosity);
  c.inverse_min_separation_ratio = broadcast(p.inverse_min_separation_ratio);
  c.floor_shape = broadcast(p.floor_tangential_shape);
  c.surface_tension = broadcast(p.liquid.surface_tension);
  c.min_active_volume = broadcast(min_active_bridge_volume);
  c.angle = {broadcast(p.cos_contact_angle), broadcast(p.sin_contact_angle), p.cos_contact_angle,
             p.sin_contact_angle};
  c.capillary = p.capillary;
  c.rabinovich = p.rabinovich;
  c.forms_on_approach = p.forms_on_approach;
  c.tangential = p.tangential;
  return c;
}

/// Bit l set where byte l of `flag_bytes` has `flag` set (one bit of pair_flag): each byte's
/// bit moved to bit 0 of its byte, then the eight bytes' bits gathered into the top byte by one
/// product, whose partial products fall on distinct bits (no carries).
constexpr int lanes_with_flag(std::uint64_t flag_bytes, std::uint8_t flag) {
  const std::uint64_t ones = (flag_bytes >> std::countr_zero(flag)) & 0x0101010101010101ULL;
  return static_cast<int>((ones * 0x0102040810204080ULL) >> 56U);
}
static_assert(lanes_with_flag(0x0000000000000100ULL, 1) == 0b10);
static_assert(lanes_with_flag(0x4001000001000040ULL, 0x40) == 0b10000001);
static_assert(lanes_with_flag(0xFFFFFFFFFFFFFFFFULL, 0x08) == 0xFF);

/// Bits of the lanes where the bridge of `volume` holds at `gap` (bridge_holds).
PENDULAR_LANES_INLINE int within_rupture_bits(const NaseLaneConstants& c, V gap, V cut, V volume) {
  return lane_bits(bridge_holds(gap, cut, c.rupture_cube_scale, volume));
}

/// Off the common path (a bridge forms or ruptures, a pair without one): the scalar loop's
/// geometry and evaluation of staged pair q. Neither model gives a hard-sphere rebound, so there
/// is no rebound list. Out of line, as the common path runs faster without it inlined.
template <class Model>
[[gnu::noinline]] void evaluate_lane_as_scalar(const Model& model, const WetContactArrays& w,
                                               const StagedPairs& s, std::size_t q) noexcept {
  const DryContactArrays& a = w.contact;
  const std::size_t k = s.slot[q];
  const std::uint32_t i = s.i[q];
  const std::uint32_t j = s.j[q];
  PairGeometry g;
  fill_pair_geometry(g, s.separation.at(q), a.velocity[i], a.velocity[j], a.radius[i], a.radius[j],
                     a.mass[i], a.mass[j]);
  add_spin_sliding(g, a.angular_velocity[i], a.angular_velocity[j]);
  const PairMaterial& m = a.materials[a.material[i] * a.material_count + a.material[j]];
  PairState state = unpack_state(a.state_values[k], a.state_flags[k]);
  evaluate_list_pair(
      model, HertzContact{}, g, k, i, j, state, w.film, m,
      a.angular_velocity[i] - a.angular_velocity[j], a.time_step,
      ListPairSinks{a.force, a.torque, w.liquid_change, a.first_slot, w.events, nullptr});
  pack_state(state, a.state_values[k], a.state_flags[k]);
}

/// Stage 3: the model, pair states and forces of the staged pairs from `first`; `count`
/// (1 .. lanes) of the lanes are real pairs.
template <class Model>
PENDULAR_LANES_INLINE void nase_force_lanes(const Model& model, const NaseLaneConstants& c,
                                            const WetContactArrays& w, const StagedPairs& s,
                                            std::size_t first, std::size_t count,
                                            const LaneMaterial* uniform) {
  const DryContactArrays& a = w.contact;
  const V zero = zeros();
  const V overlap = load(s.overlap + first);
  const V gap = negate(overlap);             // the geometry's gap, bit for bit
  const M contact = greater(overlap, zero);  // gap < 0
  const V cut = mul(c.rupture_cut_scale, load(s.radius_sum + first));

  // The lanes' history.
  std::uint64_t flag_bytes = 0;  // lane l's flags in byte l (x86-64 is little-endian)
  std::memcpy(&flag_bytes, s.flags + first, lanes);
  const int active = lanes_with_flag(flag_bytes, pair_flag::active);
  const int bridged = lanes_with_flag(flag_bytes, pair_flag::bridge_formed);
  const int cached = lanes_with_flag(flag_bytes, pair_flag::capillary_term_cached);
  const V volume = gather(a.state_values, s.slot + first, &PairStateValues::bridge_volume);
  const int touching = lane_bits(contact);
  const int apart = lane_bits(greater(gap, zero));
  const int within = within_rupture_bits(c, gap, cut, volume);
  // within_interaction_range: easo's bridge forms at contact, washino's within the rupture
  // distance of the volume it would take. Only a lane without history asks (most lanes of a wet
  // bed hold a bridge), so washino gathers the films only then.
  const int real = (1 << count) - 1;
  int in_range = touching;
  if (c.forms_on_approach) {
    if ((real & ~active) != 0) {
      const V share_i = mul(c.bridge_volume_fraction, gather(w.film, s.i + first));
      const V share_j = mul(c.bridge_volume_fraction, gather(w.film, s.j + first));
      const V candidate = add(share_i, share_j);
      const int has_liquid = lane_bits(greater(candidate, zero));
      in_range =
          (has_liquid & within_rupture_bits(c, gap, cut, candidate)) | (~has_liquid & touching);
    }
  }
  const int skipped = ~active & ~in_range;
  const int liquid_acts = lane_bits(at_least(volume, c.min_active_volume));
  // The capillary force in overlap needs the cached term; apart it is the law itself; at a gap
  // of exactly 0 the scalar code decides.
  const int capillary_ready = c.capillary ? (touching & cached) | apart : ~0;
  const int steady = real & active & bridged & within & (~liquid_acts | capillary_ready);

  alignas(64) double out[12][lanes];
  if (steady != 0) {
    const V approach_speed = load(s.approach_speed + first);
    const V3 sliding = load(s.sliding, first);
    const V effective_radius = load(s.effective_radius + first);
    const M acts = mask_of(liquid_acts);

    // add_bridge_forces. Viscous: the Nase force above the floor S_min r_eff, apart; at the
    // floor, in overlap too, 6 pi mu r_eff u / S_min.
    const V floor_gap = mul(c.min_separation_ratio, effective_radius);
    const int beyond_floor = ~touching & lane_bits(greater(gap, floor_gap));
    V viscous = nase_viscous_force(c.six_pi_viscosity, effective_radius, approach_speed, gap,
                                   c.inverse_min_separation_ratio, mask_of(steady & beyond_floor));
    viscous = both(acts, viscous);

    alignas(64) double gap_of[lanes];
    alignas(64) double radius_of[lanes];
    store(gap_of, gap);
    store(radius_of, effective_radius);
    V capillary = zero;
    if (c.capillary) {
      // In overlap, from the cached term; apart, the law itself: Rabinovich's in the lanes, the
      // other laws lane by lane.
      int law_lanes = steady & apart & liquid_acts;
      V value = gather(a.state_values, s.slot + first, &PairStateValues::capillary_overlap_term);
      if (c.rabinovich) {
        const V scale = rabinovich_scale(effective_radius, c.surface_tension);
        value = rabinovich_capillary_in_overlap(scale, c.angle.cos, gap, value);
        if (law_lanes != 0) {
          value = pick(
              mask_of(law_lanes), value,
              rabinovich_capillary_apart(gap, effective_radius, volume, scale, c.angle, law_lanes));
          law_lanes = 0;
        }
      }
      alignas(64) double capillary_of[lanes];
      store(capillary_of, value);
      if (law_lanes != 0) {
        // The law chosen once for the lanes, not per lane.
        with_part(model.capillary, [&](const auto& law) {
          for (std::size_t l = 0; l < lanes; ++l) {
            if (((law_lanes >> l) & 1) == 0) continue;
            PairGeometry g;
            g.gap = gap_of[l];
            g.effective_radius = radius_of[l];
            g.radius_i = a.radius[s.i[first + l]];
            g.radius_j = a.radius[s.j[first + l]];
            capillary_of[l] = law.force(g, a.state_values[s.slot[first + l]].bridge_volume);
          }
        });
      }
      capillary = both(acts, load(capillary_of));
    }

    // Tangential viscous force: the damping's shape is a constant at the floor.
    alignas(64) double shape_of[lanes];
    store(shape_of, c.floor_shape);
    const int shape_lanes = steady & beyond_floor & liquid_acts;
    if (shape_lanes != 0) {  // none in a bed whose every bridge is below the floor
      for (std::size_t l = 0; l < lanes; ++l) {
        if (((shape_lanes >> l) & 1) != 0)
          shape_of[l] = TangentialLubrication::shape(radius_of[l], gap_of[l]);
      }
    }
    // Without tangential lubrication the response's tangential force is +0.
    const V3 viscous_tangential = both(
        c.tangential ? acts : mask_of(0),
        tangential_viscous_force(c.six_pi_viscosity, effective_radius, load(shape_of), sliding));

    // The solid contact adds the Mindlin force to the response's (viscous) tangential force;
    // the scalar model clears the spring apart (gap >= 0).
    const SolidContactLanes solid =
        solid_contact_lanes(a, s, first, lane_material(a, s, first, uniform), viscous_tangential);
    // pair_forces: the normal total is contact + viscous + capillary.
    store_pair_forces(s, first, add(add(solid.normal_force, viscous), capillary), solid.tangential,
                      solid.rolling, both(contact, solid.spring_kept), out);
  }

  // Pair states and the scatter, in pair order as the scalar loop. The arrays in locals and
  // the flag byte written last (a byte store may alias any memory: the compiler would reload
  // them after it), and only where it changes (most pairs' flags stay: no store to wait for).
  Vec3* const force = a.force;
  Vec3* const torque = a.torque;
  const std::size_t first_slot = a.first_slot;
  PairStateValues* const values = a.state_values;
  std::uint8_t* const flags = a.state_flags;
  for (std::size_t l = 0; l < count; ++l) {
    const int bit = 1 << l;
    if ((skipped & bit) != 0) continue;
    const std::size_t k = s.slot[first + l];
    const std::uint32_t i = s.i[first + l];
    const std::uint32_t j = s.j[first + l];
    if ((steady & bit) == 0) {
      evaluate_lane_as_scalar(model, w, s, first + l);
      continue;
    }
    // The bridge stays: no liquid moves (the scalar loop adds film - film = +0 to the buffers,
    // which changes none of them: a buffer never holds -0), and none formed now.
    // Without a branch on contact: in a bed with bridges apart, contact and no contact follow
    // each other in no pattern. The spring is +0 apart (masked in the lanes).
    values[k].tangential_spring = {out[9][l], out[10][l], out[11][l]};
    const Vec3 f{out[0][l], out[1][l], out[2][l]};
    force[i - first_slot] += f;
    force[j - first_slot] -= f;
    torque[i - first_slot] += Vec3{out[3][l], out[4][l], out[5][l]};
    torque[j - first_slot] += Vec3{out[6][l], out[7][l], out[8][l]};
    const bool in_contact = (touching & bit) != 0;
    constexpr auto touched =
        static_cast<std::uint8_t>(pair_flag::in_contact | pair_flag::ever_touched);
    constexpr auto cleared =
        static_cast<std::uint8_t>(~(pair_flag::in_contact | pair_flag::bridge_formed_now));
    // The staged flags are the pair's: only its own evaluation writes them.
    const std::uint8_t old_flags = s.flags[first + l];
    const auto updated =
        static_cast<std::uint8_t>((old_flags & cleared) | (in_contact ? touched : 0));
    if (updated != old_flags) flags[k] = updated;
  }
}

/// The forces of list pairs [begin, end), in blocks: filter, geometry, model.
template <class Model>
PENDULAR_LANES_TARGET void accumulate_nase_pairs(const Model& model,
                                                 const NaseKernelParameters& parameters,
                                                 const WetContactArrays& w, std::size_t begin,
                                                 std::size_t end) noexcept {
  const DryContactArrays& a = w.contact;
  const NaseLaneConstants constants = nase_lane_constants(parameters);
  LaneMaterial uniform_material;
  const bool uniform = a.material_count == 1;
  if (uniform) uniform_material = lane_material(a.materials);
  StagedPairs staged_pairs;
  StagedPairs& s = staged_pairs;
  std::uint32_t lower_slot = lower_slot_of_pair(a.first_pair, a.particle_count, begin);
  for (std::size_t block_start = begin; block_start < end; block_start += block) {
    const std::size_t block_end = std::min(end, block_start + block);
    const std::size_t staged =
        filter_block<WetStages::yes>(a, s, block_start, block_end, lower_slot);
    if (staged == 0) continue;
    for (std::size_t first = 0; first < staged; first += lanes) {
      geometry_lanes<WetStages::yes>(a, s, first);
    }
    for (std::size_t first = 0; first < staged; first += lanes) {
      nase_force_lanes(model, constants, w, s, first, std::min(lanes, staged - first),
                       uniform ? &uniform_material : nullptr);
    }
  }
}
