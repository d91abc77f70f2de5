#pragma once
// The paper's fitted parameters as defaults: S_min = 1.01 (nase lubrication), h_min/H = 0.2
// (fixed-gap rebound) and P_GT = 5 MPa (glass-transition rebound) were fitted by Danczyk,
// Fullard & Holland to steel spheres (SS 316, chrome steel) in 3000 and 10000 cP silicone oil.
// Used silently with other spheres or liquids they would pass for measured values.
#include <string>
#include <vector>

#include "pendular/io/config.hpp"
#include "pendular/setup/collision_spec.hpp"

namespace pendular {

/// One warning per fitted parameter that `spec`'s parts use, that the user did not set, while
/// a sphere's material or the liquid is not one of the paper's; empty otherwise.
std::vector<std::string> fitted_default_warnings(const Config& config, const CollisionSpec& spec);

}  // namespace pendular
