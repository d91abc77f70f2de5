// The liquid-bridge laws over a lane set (docs/physics.md §3.1, §3.2; docs/capillary-laws.md),
// written once for the scalar path and every vector instruction set: liquid/liquid_laws.hpp
// compiles them for the scalar set (core/scalar_lanes.hpp), force/simd/each_instruction_set.inc
// for AVX2 and AVX-512. The includer has defined the lane types and operations and
// PENDULAR_LANES_INLINE in the enclosing namespace (see contact/contact_laws.inc), and
// liquid/capillary_series.hpp before it. No include guard: each lane set includes it once.

/// The series c[0] + c[1] y + ... + c[N-1] y^(N-1) of 9 or 10 terms by Estrin's scheme: pairs
/// of terms, then pairs of pairs, so that the chain of dependent products and sums is 7 deep
/// instead of Horner's 18 (the filling angle's series sits on the wet kernel's critical path).
template <std::size_t N>
PENDULAR_LANES_INLINE V estrin_series(const std::array<double, N>& c, V y) {
  static_assert(N == 9 || N == 10);
  const V y2 = mul(y, y);
  const V y4 = mul(y2, y2);
  const V low = add(add(broadcast(c[0]), mul(broadcast(c[1]), y)),
                    mul(add(broadcast(c[2]), mul(broadcast(c[3]), y)), y2));
  const V high = add(add(broadcast(c[4]), mul(broadcast(c[5]), y)),
                     mul(add(broadcast(c[6]), mul(broadcast(c[7]), y)), y2));
  V last = broadcast(c[8]);
  if constexpr (N == 10) last = add(broadcast(c[8]), mul(broadcast(c[9]), y));
  return add(add(low, mul(high, y4)), mul(last, mul(y4, y4)));
}

/// -2 pi r_eff gamma: the scale of Rabinovich's force.
PENDULAR_LANES_INLINE V rabinovich_scale(V effective_radius, V surface_tension) {
  return mul(mul(broadcast(-2.0 * pi), effective_radius), surface_tension);
}

/// cos theta and sin theta of the contact angle, as lanes and as the scalars that a lane's libm
/// fallback and the choice of the filling term's form take.
struct ContactAngleLanes {
  V cos;
  V sin;
  double cos_value;
  double sin_value;
};

/// Rabinovich et al. with the solids apart (gap > 0): `scale` [cos theta / (1 + h/(2 d_sp)) +
/// sin alpha sin(alpha + theta)]. With q = sqrt(1 + 2 V_b/(pi r_eff h^2)) the half-width is
/// d_sp = h (q - 1)/2, so 1 + h/(2 d_sp) = q/(q - 1) and alpha^2 = 2 d_sp/r_eff =
/// (h/r_eff)(q - 1): two divisions and one root. sin(alpha + theta) is expanded; at theta = 0
/// the term is sin^2 alpha, from the series in alpha^2 with no root for alpha itself. The lanes
/// of `used` whose filling angle exceeds series_angle_limit take libm's sine and cosine.
PENDULAR_LANES_INLINE V rabinovich_capillary_apart(V gap, V effective_radius, V bridge_volume,
                                                   V scale, const ContactAngleLanes& angle,
                                                   int used) {
  const V one = broadcast(1.0);
  const V cos_contact_angle = angle.cos;
  const double cos_theta = angle.cos_value;
  const double sin_theta = angle.sin_value;
  const V inverse_area = div(one, mul(mul(mul(broadcast(pi), effective_radius), gap), gap));
  const V q = root(add(one, mul(mul(broadcast(2.0), bridge_volume), inverse_area)));
  const V neck = mul(cos_contact_angle, sub(one, div(one, q)));
  const V alpha_squared =
      mul(mul(mul(mul(mul(broadcast(pi), gap), gap), gap), inverse_area), sub(q, one));
  const int large =
      used & ~lane_bits(at_most(alpha_squared, broadcast(series_angle_limit_squared)));
  V filling = zeros();  // sin alpha sin(alpha + theta)
  if (large != used) {
    const V sine_over_angle = estrin_series(sine_series, alpha_squared);
    if (sin_theta != 0.0) {
      const V sine = mul(root(alpha_squared), sine_over_angle);
      const V cosine = estrin_series(cosine_series, alpha_squared);
      filling = mul(sine, add(mul(sine, cos_contact_angle), mul(cosine, angle.sin)));
    } else {
      filling = mul(mul(mul(alpha_squared, sine_over_angle), sine_over_angle), cos_contact_angle);
    }
  }
  if (large != 0) {
    filling = with_each_lane(large, filling, alpha_squared, [=](double angle_squared) {
      return rabinovich_filling_term_libm(angle_squared, cos_theta, sin_theta);
    });
  }
  return mul(scale, add(neck, filling));
}

/// Rabinovich's overlap branch (gap <= 0): `scale` cos theta [1 - h sqrt(pi r_eff / (2 V_b))],
/// with `overlap_term` = sqrt(pi r_eff / (2 V_b)).
PENDULAR_LANES_INLINE V rabinovich_capillary_in_overlap(V scale, V cos_contact_angle, V gap,
                                                        V overlap_term) {
  return mul(mul(scale, cos_contact_angle), sub(broadcast(1.0), mul(gap, overlap_term)));
}

/// Nase lubrication 6 pi mu r_eff^2 u / max(h, S_min r_eff): `beyond_floor` the lanes apart
/// with the gap above the floor S_min r_eff; the others (the floor, and every contact) take
/// 6 pi mu r_eff u / S_min, without a division.
PENDULAR_LANES_INLINE V nase_viscous_force(V six_pi_viscosity, V effective_radius, V approach_speed,
                                           V gap, V inverse_min_separation_ratio, M beyond_floor) {
  V force = mul(mul(mul(six_pi_viscosity, effective_radius), approach_speed),
                inverse_min_separation_ratio);
  if (lane_bits(beyond_floor) != 0) {  // the division only where a lane needs it
    const V prefactor = mul(mul(six_pi_viscosity, effective_radius), effective_radius);
    force =
        pick(beyond_floor, force, mul(mul(prefactor, approach_speed), div(broadcast(1.0), gap)));
  }
  return force;
}

/// Tangential lubrication on i: -6 pi mu r_eff shape v_t, `shape` = 8/15 ln(r_eff/h) + 0.9588
/// at the regularised gap (a logarithm, which the callers take from libm lane by lane).
PENDULAR_LANES_INLINE V3 tangential_viscous_force(V six_pi_viscosity, V effective_radius, V shape,
                                                  const V3& sliding) {
  return scale(sliding, negate(mul(mul(six_pi_viscosity, effective_radius), shape)));
}

/// Whether a bridge of `bridge_volume` holds at `gap`: below the cut-off (S_max - 1)(r_i + r_j)
/// and either closed or within Lian's distance, gap^3 < (1 + theta/2)^3 V_b without the cube
/// root (`cube_scale` = (1 + theta/2)^3).
PENDULAR_LANES_INLINE M bridge_holds(V gap, V cut, V cube_scale, V bridge_volume) {
  const M within_lian = less(mul(mul(gap, gap), gap), mul(cube_scale, bridge_volume));
  return both_true(less(gap, cut), either(at_most(gap, zeros()), within_lian));
}
