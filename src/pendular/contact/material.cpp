#include "pendular/contact/material.hpp"

#include <cmath>

#include "pendular/contact/restitution.hpp"

namespace pendular {

double effective_modulus(const Material& a, const Material& b) noexcept {
  return 1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
}

double effective_shear_modulus(const Material& a, const Material& b) noexcept {
  return 1.0 / (2.0 * (2.0 - a.poisson_ratio) * (1.0 + a.poisson_ratio) / a.youngs_modulus +
                2.0 * (2.0 - b.poisson_ratio) * (1.0 + b.poisson_ratio) / b.youngs_modulus);
}

PairMaterial make_pair_material(const Material& a, const Material& b, double restitution) noexcept {
  PairMaterial p;
  p.effective_modulus = effective_modulus(a, b);
  p.restitution = restitution;
  p.damping_beta = damping_beta_from_restitution(restitution);
  p.effective_shear_modulus = effective_shear_modulus(a, b);
  // sqrt(5/6): the Hertz spring's effective stiffness relative to S_n (Tsuji et al. 1992); the
  // Mindlin damping uses the same factor with the tangential stiffness.
  const double factor = -2.0 * std::sqrt(5.0 / 6.0) * p.damping_beta;
  p.hertz_damping_scale = factor * std::sqrt(2.0 * p.effective_modulus);
  p.mindlin_damping_scale = factor * std::sqrt(8.0 * p.effective_shear_modulus);
  return p;
}

MaterialPairTable::MaterialPairTable(const std::vector<Material>& materials,
                                     const std::vector<std::vector<double>>& restitution)
    : count_(materials.size()), table_(count_ * count_), materials_(materials) {
  for (std::size_t i = 0; i < count_; ++i) {
    for (std::size_t j = 0; j < count_; ++j) {
      table_[i * count_ + j] = make_pair_material(materials[i], materials[j], restitution[i][j]);
    }
  }
}

void MaterialPairTable::set_friction(MaterialIndex a, MaterialIndex b, double friction,
                                     double rolling_friction) {
  for (PairMaterial* p : {&table_[a * count_ + b], &table_[b * count_ + a]}) {
    p->friction = friction;
    p->rolling_friction = rolling_friction;
  }
}

}  // namespace pendular
