// The solid-contact laws over a lane set (docs/physics.md §2), written once for the scalar path
// and every vector instruction set: contact/contact_laws.hpp compiles them for the scalar set
// (core/scalar_lanes.hpp), force/simd/each_instruction_set.inc for AVX2 and AVX-512. The
// includer has defined, in the enclosing namespace, the lane types V (doubles), M (their
// masks), V3 (three V), their operations (add, mul, pick, both, lane_bits, dot, cross, ...) and
// PENDULAR_LANES_INLINE. No include guard: each lane set includes this file once.
//
// A law takes per-lane values, not the geometry or material structs, as the sets hold those
// differently (one struct against staged arrays). Masked work is skipped with a branch on
// lane_bits only where some lane needs it rarely (a slipping contact, a rolling one): in the
// scalar set that branch is the plain `if`.

/// While the solids overlap (gap < 0, else 0): sqrt(r_eff delta) and sqrt(sqrt(r_eff delta)
/// m_eff) from the gap, radius and mass already in `g`; the Hertz and Mindlin springs and
/// dampings share them. One lane skips them apart (most pairs of a list); in a vector of
/// several, a lane in contact is the rule, and the roots cost less than a branch on "no lane
/// touches" would lose to misprediction.
template <class Geometry>
PENDULAR_LANES_INLINE void set_contact_roots(Geometry& g) {
  const V zero = zeros();
  const M contact = less(g.gap, zero);
  g.contact_root = zero;
  g.contact_root_mass = zero;
  if (lanes > 1 || lane_bits(contact) != 0) {
    g.contact_root = both(contact, root(mul(g.effective_radius, negate(g.gap))));
    g.contact_root_mass = both(contact, root(mul(g.contact_root, g.effective_mass)));
  }
}

/// The kinematics of a pair (docs/physics.md §1) into `g`, a PairGeometry in the scalar set or
/// its lanes' counterpart (the same fields): from the centre separation d = x_j - x_i, the
/// velocities, radii and masses, the contact roots included. The square roots of the distance
/// and of the overlap form the pair's longest dependency chain, so nothing else waits in it: the
/// effective radius and mass come from their own division, the normal from another.
template <class Geometry>
PENDULAR_LANES_INLINE void fill_pair_geometry(Geometry& g, const V3& d, const V3& v_i,
                                              const V3& v_j, V r_i, V r_j, V m_i, V m_j) {
  const V one = broadcast(1.0);
  const V radius_sum = add(r_i, r_j);
  const V mass_sum = add(m_i, m_j);
  const V inverse_sums = div(one, mul(radius_sum, mass_sum));  // one division for both sums
  const V inverse_radius_sum = mul(inverse_sums, mass_sum);
  g.radius_i = r_i;
  g.radius_j = r_j;
  g.effective_radius = mul(mul(r_i, r_j), inverse_radius_sum);
  g.effective_mass = mul(mul(m_i, m_j), mul(inverse_sums, radius_sum));
  g.distance = root(dot(d, d));
  g.gap = sub(sub(g.distance, r_i), r_j);
  set_contact_roots(g);
  g.normal = scale(d, div(one, g.distance));
  g.relative_velocity = sub(v_i, v_j);
  g.approach_speed = dot(g.relative_velocity, g.normal);
  g.lever_arm_i = mul(mul(g.distance, r_i), inverse_radius_sum);
  g.lever_arm_j = mul(mul(g.distance, r_j), inverse_radius_sum);
  // The contact point divides the centre line in the ratio r_i : r_j, so that tangential forces
  // conserve angular momentum exactly at any gap.
  g.tangential_velocity = sub(g.relative_velocity, scale(g.normal, g.approach_speed));
}

/// The spins' part of the sliding velocity at the contact point.
template <class Geometry>
PENDULAR_LANES_INLINE void add_spin_sliding(Geometry& g, const V3& w_i, const V3& w_j) {
  g.tangential_velocity =
      add(g.tangential_velocity,
          cross(add(scale(w_i, g.lever_arm_i), scale(w_j, g.lever_arm_j)), g.normal));
}

/// Hertz spring force k_n delta with k_n = `stiffness_scale` sqrt(r_eff delta) (4/3 E* for
/// `stiffness_scale`; `contact_root` = sqrt(r_eff delta)).
PENDULAR_LANES_INLINE V hertz_spring_force(V stiffness_scale, V contact_root, V overlap) {
  return mul(mul(stiffness_scale, contact_root), overlap);
}

/// Hertz damping force -2 sqrt(5/6) beta sqrt(S_n m_eff) u (`damping_scale` the material's
/// -2 sqrt(5/6) beta sqrt(2 E*); `contact_root_mass` = sqrt(sqrt(r_eff delta) m_eff)).
PENDULAR_LANES_INLINE V hertz_damping_force(V damping_scale, V contact_root_mass,
                                            V approach_speed) {
  return mul(mul(damping_scale, contact_root_mass), approach_speed);
}

/// The Mindlin force on i and the spring it leaves.
struct MindlinLanes {
  V3 force;
  V3 spring;
};

/// Mindlin tangential force of a solid contact: the stored displacement `spring_before` turned
/// into the contact plane (its normal component dropped, as LAMMPS gran/hertz/history; the
/// length it loses is second order in the rotation per step), advanced by the sliding velocity
/// over the step, on a spring k_t = `stiffness_scale` sqrt(r_eff delta) (8 G*), damped with the
/// normal law's restitution (`damping_scale` the material's; the damping as the Hertz one with
/// the tangential stiffness) and capped by Coulomb mu |F_n|. Where it slips, the force is the
/// elastic one scaled to the cap and the displacement shortened so the spring holds exactly
/// that force.
PENDULAR_LANES_INLINE MindlinLanes mindlin_force(const V3& spring_before, const V3& normal,
                                                 const V3& sliding, V time_step, V stiffness_scale,
                                                 V contact_root, V friction, V normal_force,
                                                 V damping_scale, V contact_root_mass) {
  const V3 turned = sub(spring_before, scale(normal, dot(spring_before, normal)));
  const V3 spring = add(turned, scale(sliding, time_step));
  const V stiffness = mul(stiffness_scale, contact_root);
  const V3 elastic = scale(spring, negate(stiffness));
  const V limit = mul(friction, magnitude(normal_force));
  const V squared = dot(elastic, elastic);
  const M slips = greater(squared, mul(limit, limit));
  const V damping = mul(damping_scale, contact_root_mass);
  // Locals, not the returned struct's members, under the branch: GCC keeps those in registers.
  V3 force = sub(elastic, scale(sliding, damping));
  V3 spring_after = spring;
  if (lane_bits(slips) != 0) {  // the Coulomb root and division only where a lane slips
    const V coulomb_scale = div(limit, root(squared));
    force = pick(slips, force, scale(elastic, coulomb_scale));
    spring_after = pick(slips, spring, scale(spring, coulomb_scale));
  }
  return {force, spring_after};
}

/// Rolling-resistance torque on i (j gets the opposite): mu_r |F_n| r_eff against the relative
/// spin w_i - w_j, zero where the spins agree.
PENDULAR_LANES_INLINE V3 rolling_resistance(const V3& relative_spin, V rolling_friction,
                                            V normal_force, V effective_radius) {
  const V zero = zeros();
  const V spin = root(dot(relative_spin, relative_spin));
  const M rolls = differs(spin, zero);
  if (lane_bits(rolls) == 0) return V3{zero, zero, zero};
  const V torque_scale =
      div(mul(mul(negate(rolling_friction), magnitude(normal_force)), effective_radius), spin);
  return both(rolls, scale(relative_spin, torque_scale));
}

/// The force on i (j gets the opposite) and the torques on both.
struct PairForces {
  V3 on_i;
  V3 torque_i;
  V3 torque_j;
};

/// The pair's forces from the normal total (repulsive positive, contact + viscous + capillary),
/// the tangential force on i and the rolling torque on i, with the lever arms from each centre
/// to the contact point: the normal part pushes i against n; i's arm points along n, j's against
/// it, and j's force is opposite, so both torques of the tangential force have the same sign.
PENDULAR_LANES_INLINE PairForces pair_forces_of(const V3& normal, V normal_total,
                                                const V3& tangential, const V3& rolling, V lever_i,
                                                V lever_j) {
  const V3 arm_cross_force = cross(normal, tangential);
  return {sub(tangential, scale(normal, normal_total)),
          add(scale(arm_cross_force, lever_i), rolling),
          sub(scale(arm_cross_force, lever_j), rolling)};
}
