#include "pendular/contact/material.hpp"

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

MaterialPairTable::MaterialPairTable(const std::vector<Material>& materials,
                                     const std::vector<std::vector<double>>& restitution)
    : count_(materials.size()), table_(count_ * count_), materials_(materials) {
  for (std::size_t i = 0; i < count_; ++i) {
    for (std::size_t j = 0; j < count_; ++j) {
      PairMaterial& p = table_[i * count_ + j];
      p.effective_modulus = effective_modulus(materials[i], materials[j]);
      p.restitution = restitution[i][j];
      p.damping_beta = damping_beta_from_restitution(p.restitution);
      p.effective_shear_modulus = effective_shear_modulus(materials[i], materials[j]);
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
