#pragma once
// Mutable access to the films of the two particles of a pair, so that bridge formation and
// rupture move liquid between films and the bridge (and nowhere else).
#include "pendular/liquid/film.hpp"

namespace pendular {

struct PairLiquid {
  double& film_i;  ///< m^3 of liquid in particle i's film
  double& film_j;
  KnownFilmThickness known_i{};  ///< the films' thickness, where the engine has it
  KnownFilmThickness known_j{};
};

}  // namespace pendular
