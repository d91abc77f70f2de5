#pragma once
// Wet beds for the engine's liquid and decomposition tests: wet glass spheres, a sheared
// packing between two moving walls, periodic in x and y, and a packing falling into the corner
// of one L-shaped mesh.
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "pendular/core/constants.hpp"
#include "pendular/engine/flow_simulation.hpp"
#include "pendular/setup/model_setup.hpp"

namespace pendular::wet_bed {

constexpr double diameter = 1e-3;
constexpr double radius = 0.5 * diameter;
inline const Material glass{2500.0, 1e6, 0.3};

inline ModelSelection wet(const std::string& model, double fraction) {
  ModelSelection s;
  s.pair_model = model;
  s.nase.liquid.viscosity = 1e-3;
  s.nase.liquid.surface_tension = 0.02;
  s.nase.bridge_volume_fraction = fraction;
  return s;
}

inline ParticleInit wet_sphere(const Vec3& x, double liquid, const Vec3& v = {}) {
  ParticleInit p;
  p.position = x;
  p.velocity = v;
  p.radius = radius;
  p.density = glass.density;
  p.liquid_volume = liquid;
  return p;
}

inline MaterialPairTable frictional() {
  MaterialPairTable t({glass}, {{0.5}});
  t.set_friction(0, 0, 0.5, 0.0);
  return t;
}

/// 2000 wet spheres (20 layers of a jittered 10 x 10 lattice of the given spacing in diameters,
/// periodic in x and y, random velocities) sheared between a floor moving at +U and a ceiling at
/// -U, both touching the packing (no gravity, so the packing fills the gap): bridges keep forming
/// and rupturing. With `processes`, the domain is decomposed over them.
inline FlowSimulation sheared_bed(const ModelSelection& m, int threads, double spacing = 1.02,
                                  const ProcessGroup* processes = nullptr,
                                  bool balance_by_time = false) {
  const double a = spacing * diameter;
  const int side = 10;
  const int layers = 20;
  const double film = 0.01 * sphere_volume(radius);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> jitter(-0.005 * diameter, 0.005 * diameter);
  std::normal_distribution<double> speed(0.0, 0.02);
  ParticleStore p;
  for (int z = 0; z < layers; ++z)
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x)
        p.add(wet_sphere({(x + 0.5) * a + jitter(rng), (y + 0.5) * a + jitter(rng),
                          radius + 0.01 * diameter + z * a},
                         film, {speed(rng), speed(rng), speed(rng)}));
  const double top = (layers - 1) * a + diameter + 0.02 * diameter;
  const double u = 0.1;
  Wall floor;
  floor.name = "floor";
  PlaneWall bottom;
  bottom.normal = {0, 0, 1};
  bottom.velocity = {u, 0, 0};
  floor.shape = bottom;
  floor.material = glass;
  floor.friction = 0.5;
  Wall ceiling = floor;
  ceiling.name = "ceiling";
  PlaneWall lid;
  lid.point = {0, 0, top};
  lid.normal = {0, 0, -1};
  lid.velocity = {-u, 0, 0};
  ceiling.shape = lid;
  FlowSettings s;
  s.domain.lo = {0, 0, -diameter};
  s.domain.hi = {side * a, side * a, top + diameter};
  s.domain.periodic = {true, true, false};
  s.time_step = 5e-6;
  s.skin = 0.1 * diameter;
  s.threads = threads;
  s.processes = processes;
  s.balance_by_time = balance_by_time;
  return {p, frictional(), make_contact_law(m), make_pair_model(m), {floor, ceiling}, s};
}

/// 1000 wet spheres (a jittered 10 x 10 x 10 lattice of 1.1 d) falling, under gravity tilted
/// towards +x, into the corner of one mesh shaped as an L: the floor z = 0 and the side wall
/// x = L in four triangles, periodic in y, closed at x = 0 by a plane. The spheres along the
/// corner touch both faces of the mesh, each a link of its own. With `processes`, decomposed.
inline FlowSimulation corner_bed(const ModelSelection& m, int threads,
                                 const ProcessGroup* processes = nullptr) {
  const double a = 1.1 * diameter;
  const int side = 10;
  const double length = side * a;
  const double film = 0.01 * sphere_volume(radius);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> jitter(-0.02 * diameter, 0.02 * diameter);
  ParticleStore p;
  for (int z = 0; z < side; ++z)
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x)
        p.add(wet_sphere({(x + 0.5) * a + jitter(rng), (y + 0.5) * a + jitter(rng),
                          radius + 0.05 * diameter + z * a},
                         film));
  const double top = side * a + 2 * diameter;
  // The mesh spans y beyond the periodic box, so that every image of a sphere meets it.
  const double y0 = -2 * diameter;
  const double y1 = length + 2 * diameter;
  std::vector<Vec3> v{{0, y0, 0}, {length, y0, 0},   {length, y1, 0},
                      {0, y1, 0}, {length, y0, top}, {length, y1, top}};
  std::vector<std::array<std::uint32_t, 3>> t{{0, 1, 2}, {0, 2, 3}, {1, 4, 5}, {1, 5, 2}};
  Wall corner;
  corner.name = "corner";
  corner.shape = make_mesh_wall(std::make_shared<const TriangleMesh>(v, t));
  corner.material = glass;
  corner.friction = 0.5;
  Wall back = corner;
  back.name = "back";
  PlaneWall plane;
  plane.normal = {1, 0, 0};
  back.shape = plane;
  FlowSettings s;
  s.domain.lo = {-diameter, 0, -diameter};
  s.domain.hi = {length + diameter, length, top + diameter};
  s.domain.periodic = {false, true, false};
  s.gravity = {4.0, 0, -9.81};
  s.time_step = 5e-6;
  s.skin = 0.1 * diameter;
  s.threads = threads;
  s.processes = processes;
  return {p, frictional(), make_contact_law(m), make_pair_model(m), {corner, back}, s};
}

}  // namespace pendular::wet_bed
