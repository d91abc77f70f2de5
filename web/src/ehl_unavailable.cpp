// The browser build leaves out the elastohydrodynamic reference (it needs SUNDIALS and GSL, which
// are not compiled to WebAssembly): model.name = "ehl" is refused there with a message, as any
// other input the build cannot run.
#include "pendular/core/error.hpp"
#include "pendular/experiments/collision.hpp"

namespace pendular {

CollisionResult run_ehl_collision(const CollisionSpec& /*spec*/,
                                  std::vector<TrajectorySample>* /*trajectory*/) {
  throw InputError(
      "model.name: error: 'ehl' (the elastohydrodynamic reference) is not in the browser build; "
      "run it with the pendular program (pendular collide --set model.name=ehl)");
}

}  // namespace pendular
