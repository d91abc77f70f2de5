// What the vector lane sets share beyond their operations (lane_ops_avx2.inc,
// lane_ops_avx512.inc, included just before in the same namespace): the three-component lane
// type V3 and the call of a scalar function in some lanes. The laws (contact/contact_laws.inc,
// liquid/liquid_laws.inc) are written in these terms; the scalar set's counterparts are in
// core/scalar_lanes.hpp.

/// Three lanes-wide components; every operation as Vec3's, component by component.
struct V3 {
  V x, y, z;
};
PENDULAR_LANES_INLINE V3 add(const V3& a, const V3& b) {
  return {add(a.x, b.x), add(a.y, b.y), add(a.z, b.z)};
}
PENDULAR_LANES_INLINE V3 sub(const V3& a, const V3& b) {
  return {sub(a.x, b.x), sub(a.y, b.y), sub(a.z, b.z)};
}
PENDULAR_LANES_INLINE V3 scale(const V3& a, V s) {
  return {mul(a.x, s), mul(a.y, s), mul(a.z, s)};
}
PENDULAR_LANES_INLINE V dot(const V3& a, const V3& b) {
  return add(add(mul(a.x, b.x), mul(a.y, b.y)), mul(a.z, b.z));
}
PENDULAR_LANES_INLINE V3 cross(const V3& a, const V3& b) {
  return {sub(mul(a.y, b.z), mul(a.z, b.y)), sub(mul(a.z, b.x), mul(a.x, b.z)),
          sub(mul(a.x, b.y), mul(a.y, b.x))};
}
PENDULAR_LANES_INLINE V3 pick(M mask, const V3& when_false, const V3& when_true) {
  return {pick(mask, when_false.x, when_true.x), pick(mask, when_false.y, when_true.y),
          pick(mask, when_false.z, when_true.z)};
}
PENDULAR_LANES_INLINE V3 both(M mask, const V3& a) {
  return {both(mask, a.x), both(mask, a.y), both(mask, a.z)};
}
/// The Vec3s at p[0 .. lanes - 1].
PENDULAR_LANES_INLINE V3 gather(const Vec3* const* p) {
  V3 v;
  gather(p, v.x, v.y, v.z);
  return v;
}
/// The Vec3s of particles index[0 .. lanes - 1] in `base`.
PENDULAR_LANES_INLINE V3 gather(const Vec3* base, const std::uint32_t* index) {
  const Vec3* p[lanes];
  for (std::size_t l = 0; l < lanes; ++l) p[l] = base + index[l];
  return gather(p);
}

/// PairGeometry's fields as lanes, for the geometry law (contact/contact_laws.inc).
struct PairGeometryLanes {
  V3 normal;
  V distance, gap, approach_speed;
  V3 relative_velocity, tangential_velocity;
  V lever_arm_i, lever_arm_j, radius_i, radius_j, effective_radius, effective_mass;
  V contact_root, contact_root_mass;
};

/// f(argument) in the lanes of `bits`, `current` in the others: how a law calls a scalar
/// function (libm's) that has no lane version.
template <class F>
PENDULAR_LANES_INLINE V with_each_lane(int bits, V current, V argument, F f) {
  alignas(64) double argument_of[lanes];
  alignas(64) double value_of[lanes];
  store(argument_of, argument);
  store(value_of, current);
  for (std::size_t l = 0; l < lanes; ++l) {
    if (((bits >> l) & 1) != 0) value_of[l] = f(argument_of[l]);
  }
  return load(value_of);
}
