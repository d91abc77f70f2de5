// Lane operations of the contact kernels for AVX-512F: eight doubles per vector, compare
// results in mask registers. Included by each_instruction_set.inc inside a namespace of its own,
// after PENDULAR_LANES_INLINE (target "avx512f", always_inline) is defined; the kernels' stages
// (pair_stages.inc and the kernels' own) are written in these terms. The operations round as
// the AVX2 ones and the scalar path (IEEE square root and division, no fused multiply-add).

constexpr std::size_t lanes = 8;
using V = __m512d;
using M = __mmask8;  ///< bit l set where lane l is true

PENDULAR_LANES_INLINE V broadcast(double a) {
  return _mm512_set1_pd(a);
}
PENDULAR_LANES_INLINE V zeros() {
  return _mm512_setzero_pd();
}
PENDULAR_LANES_INLINE V load(const double* p) {
  return _mm512_load_pd(p);
}
PENDULAR_LANES_INLINE void store(double* p, V a) {
  _mm512_store_pd(p, a);
}
PENDULAR_LANES_INLINE V add(V a, V b) {
  return _mm512_add_pd(a, b);
}
PENDULAR_LANES_INLINE V sub(V a, V b) {
  return _mm512_sub_pd(a, b);
}
PENDULAR_LANES_INLINE V mul(V a, V b) {
  return _mm512_mul_pd(a, b);
}
PENDULAR_LANES_INLINE V div(V a, V b) {
  return _mm512_div_pd(a, b);
}
PENDULAR_LANES_INLINE V root(V a) {
  return _mm512_sqrt_pd(a);
}
/// -a exactly (the scalar unary minus flips the sign bit; integer xor needs no AVX512DQ).
PENDULAR_LANES_INLINE V negate(V a) {
  return _mm512_castsi512_pd(
      _mm512_xor_si512(_mm512_castpd_si512(a), _mm512_castpd_si512(_mm512_set1_pd(-0.0))));
}
PENDULAR_LANES_INLINE V magnitude(V a) {
  return _mm512_castsi512_pd(
      _mm512_andnot_si512(_mm512_castpd_si512(_mm512_set1_pd(-0.0)), _mm512_castpd_si512(a)));
}
PENDULAR_LANES_INLINE M less(V a, V b) {
  return _mm512_cmp_pd_mask(a, b, _CMP_LT_OQ);
}
PENDULAR_LANES_INLINE M greater(V a, V b) {
  return _mm512_cmp_pd_mask(a, b, _CMP_GT_OQ);
}
PENDULAR_LANES_INLINE M at_least(V a, V b) {
  return _mm512_cmp_pd_mask(a, b, _CMP_GE_OQ);
}
PENDULAR_LANES_INLINE M at_most(V a, V b) {
  return _mm512_cmp_pd_mask(a, b, _CMP_LE_OQ);
}
/// a != b as the scalar operator: true where either is NaN.
PENDULAR_LANES_INLINE M differs(V a, V b) {
  return _mm512_cmp_pd_mask(a, b, _CMP_NEQ_UQ);
}
PENDULAR_LANES_INLINE M both_true(M a, M b) {
  return static_cast<M>(a & b);
}
PENDULAR_LANES_INLINE M either(M a, M b) {
  return static_cast<M>(a | b);
}
PENDULAR_LANES_INLINE int lane_bits(M a) {
  return a;
}
/// The mask with lane l true where bit l of `bits` is set.
PENDULAR_LANES_INLINE M mask_of(int bits) {
  return static_cast<M>(bits);
}
/// a where the mask is true, else +0.
PENDULAR_LANES_INLINE V both(M mask, V a) {
  return _mm512_maskz_mov_pd(mask, a);
}
PENDULAR_LANES_INLINE V pick(M mask, V when_false, V when_true) {
  return _mm512_mask_blend_pd(mask, when_false, when_true);
}
/// The doubles at index[0..7] in `base`.
PENDULAR_LANES_INLINE V gather(const double* base, const std::uint32_t* index) {
  return _mm512_set_pd(base[index[7]], base[index[6]], base[index[5]], base[index[4]],
                       base[index[3]], base[index[2]], base[index[1]], base[index[0]]);
}
/// One field of the pair states base[slot[0 .. 7]]: the loads go straight into the vector
/// (stores of eight doubles to memory and one vector load of them would wait for the stores).
PENDULAR_LANES_INLINE V gather(const PairStateValues* base, const std::size_t* slot,
                               double PairStateValues::*member) {
  return _mm512_set_pd(base[slot[7]].*member, base[slot[6]].*member, base[slot[5]].*member,
                       base[slot[4]].*member, base[slot[3]].*member, base[slot[2]].*member,
                       base[slot[1]].*member, base[slot[0]].*member);
}
/// One field of the eight lanes' materials.
PENDULAR_LANES_INLINE V gather(const PairMaterial* const* m, double PairMaterial::*member) {
  return _mm512_set_pd(m[7]->*member, m[6]->*member, m[5]->*member, m[4]->*member, m[3]->*member,
                       m[2]->*member, m[1]->*member, m[0]->*member);
}
/// The x and y of the Vec3s at a and b, and of c and d, in one 256-bit vector.
PENDULAR_LANES_INLINE __m256d pair_xy(const Vec3* a, const Vec3* b) {
  return _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(&a->x)), _mm_loadu_pd(&b->x), 1);
}
/// The components of the Vec3s at p[0..7]: 16-byte loads of x and y and a transpose, as the
/// AVX2 lanes (gathers are slower on the processors measured).
PENDULAR_LANES_INLINE void gather(const Vec3* const* p, V& x, V& y, V& z) {
  const V xy_even =
      _mm512_insertf64x4(_mm512_castpd256_pd512(pair_xy(p[0], p[2])), pair_xy(p[4], p[6]), 1);
  const V xy_odd =
      _mm512_insertf64x4(_mm512_castpd256_pd512(pair_xy(p[1], p[3])), pair_xy(p[5], p[7]), 1);
  x = _mm512_unpacklo_pd(xy_even, xy_odd);
  y = _mm512_unpackhi_pd(xy_even, xy_odd);
  z = _mm512_set_pd(p[7]->z, p[6]->z, p[5]->z, p[4]->z, p[3]->z, p[2]->z, p[1]->z, p[0]->z);
}
