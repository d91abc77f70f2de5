// Lane operations of the contact kernels for AVX2: four doubles per vector, compare masks held
// in vectors. Included by each_instruction_set.inc inside a namespace of its own,
// after PENDULAR_LANES_INLINE (target "avx2", always_inline) is defined; the kernels' stages
// (pair_stages.inc and the kernels' own) are written in these terms.
// No "fma" in the target: the compiler must not fuse a product into a sum, or the lanes would
// round differently from the scalar path.

constexpr std::size_t lanes = 4;
using V = __m256d;
using M = __m256d;  ///< all bits set in a lane where true

PENDULAR_LANES_INLINE V broadcast(double a) {
  return _mm256_set1_pd(a);
}
PENDULAR_LANES_INLINE V zeros() {
  return _mm256_setzero_pd();
}
PENDULAR_LANES_INLINE V load(const double* p) {
  return _mm256_load_pd(p);
}
PENDULAR_LANES_INLINE void store(double* p, V a) {
  _mm256_store_pd(p, a);
}
PENDULAR_LANES_INLINE V add(V a, V b) {
  return _mm256_add_pd(a, b);
}
PENDULAR_LANES_INLINE V sub(V a, V b) {
  return _mm256_sub_pd(a, b);
}
PENDULAR_LANES_INLINE V mul(V a, V b) {
  return _mm256_mul_pd(a, b);
}
PENDULAR_LANES_INLINE V div(V a, V b) {
  return _mm256_div_pd(a, b);
}
PENDULAR_LANES_INLINE V root(V a) {
  return _mm256_sqrt_pd(a);
}
/// -a exactly (the scalar unary minus flips the sign bit).
PENDULAR_LANES_INLINE V negate(V a) {
  return _mm256_xor_pd(a, _mm256_set1_pd(-0.0));
}
PENDULAR_LANES_INLINE V magnitude(V a) {
  return _mm256_andnot_pd(_mm256_set1_pd(-0.0), a);
}
PENDULAR_LANES_INLINE M less(V a, V b) {
  return _mm256_cmp_pd(a, b, _CMP_LT_OQ);
}
PENDULAR_LANES_INLINE M greater(V a, V b) {
  return _mm256_cmp_pd(a, b, _CMP_GT_OQ);
}
PENDULAR_LANES_INLINE M at_least(V a, V b) {
  return _mm256_cmp_pd(a, b, _CMP_GE_OQ);
}
PENDULAR_LANES_INLINE M at_most(V a, V b) {
  return _mm256_cmp_pd(a, b, _CMP_LE_OQ);
}
/// a != b as the scalar operator: true where either is NaN.
PENDULAR_LANES_INLINE M differs(V a, V b) {
  return _mm256_cmp_pd(a, b, _CMP_NEQ_UQ);
}
PENDULAR_LANES_INLINE M both_true(M a, M b) {
  return _mm256_and_pd(a, b);
}
PENDULAR_LANES_INLINE M either(M a, M b) {
  return _mm256_or_pd(a, b);
}
/// Bit l set where lane l is true.
PENDULAR_LANES_INLINE int lane_bits(M a) {
  return _mm256_movemask_pd(a);
}
/// The mask with lane l true where bit l of `bits` is set.
PENDULAR_LANES_INLINE M mask_of(int bits) {
  const __m256i lane_bit = _mm256_set_epi64x(8, 4, 2, 1);
  const __m256i set = _mm256_and_si256(_mm256_set1_epi64x(bits), lane_bit);
  return _mm256_castsi256_pd(_mm256_cmpeq_epi64(set, lane_bit));
}
/// a where the mask is true, else +0.
PENDULAR_LANES_INLINE V both(M mask, V a) {
  return _mm256_and_pd(mask, a);
}
PENDULAR_LANES_INLINE V pick(M mask, V when_false, V when_true) {
  return _mm256_blendv_pd(when_false, when_true, mask);
}
/// The doubles at index[0..3] in `base`.
PENDULAR_LANES_INLINE V gather(const double* base, const std::uint32_t* index) {
  return _mm256_set_pd(base[index[3]], base[index[2]], base[index[1]], base[index[0]]);
}
/// One field of the pair states base[slot[0 .. 3]]: the loads go straight into the vector
/// (a store of each lane's double and one vector load of them would wait for the stores).
PENDULAR_LANES_INLINE V gather(const PairStateValues* base, const std::size_t* slot,
                               double PairStateValues::*member) {
  return _mm256_set_pd(base[slot[3]].*member, base[slot[2]].*member, base[slot[1]].*member,
                       base[slot[0]].*member);
}
/// One field of the four lanes' materials.
PENDULAR_LANES_INLINE V gather(const PairMaterial* const* m, double PairMaterial::*member) {
  return _mm256_set_pd(m[3]->*member, m[2]->*member, m[1]->*member, m[0]->*member);
}
/// The components of the Vec3s at p[0..3]. Two 16-byte loads and a scalar per lane and a
/// transpose: cheaper than three gathers on processors whose gathers are microcoded.
PENDULAR_LANES_INLINE void gather(const Vec3* const* p, V& x, V& y, V& z) {
  const V xy02 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(&p[0]->x)),
                                      _mm_loadu_pd(&p[2]->x), 1);
  const V xy13 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(&p[1]->x)),
                                      _mm_loadu_pd(&p[3]->x), 1);
  x = _mm256_unpacklo_pd(xy02, xy13);
  y = _mm256_unpackhi_pd(xy02, xy13);
  z = _mm256_set_pd(p[3]->z, p[2]->z, p[1]->z, p[0]->z);
}
