// Google Benchmark: one step of the many-particle engine on a dense frictional packing (every
// particle in contact with its lattice neighbours), dry and wet, on 1 and 2 threads; and one
// neighbour-list rebuild of that packing with a history on every contact. The peer comparison
// lives in bench/peers/bed_vs_peers.py; this is the quick check for kernel changes.
#include <benchmark/benchmark.h>

#include <array>
#include <memory>
#include <vector>

#include "pendular/engine/flow_simulation.hpp"
#include "pendular/setup/model_setup.hpp"
#include "pendular/walls/triangle_mesh.hpp"

namespace pendular {
namespace {

constexpr double radius = 0.5e-3;

/// side^3 spheres on a cubic lattice slightly closer than a diameter (all neighbours touch),
/// in a fully periodic box, with friction and, when `wet`, 1 % liquid on every particle.
FlowSimulation dense_packing(int side, const std::string& model, int threads) {
  const double spacing = 1.998 * radius;
  ParticleStore p;
  for (int z = 0; z < side; ++z)
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x) {
        ParticleInit init;
        init.position = {(x + 0.5) * spacing, (y + 0.5) * spacing, (z + 0.5) * spacing};
        init.radius = radius;
        init.density = 2500.0;
        init.liquid_volume = model == "dry" ? 0.0 : 0.01 * 4.18879 * radius * radius * radius;
        p.add(init);
      }
  MaterialPairTable materials({{2500.0, 1e7, 0.3}}, {{0.5}});
  materials.set_friction(0, 0, 0.5, 0.0);
  ModelSelection models;
  models.pair_model = model;
  models.nase.liquid.viscosity = 0.1;
  models.nase.liquid.surface_tension = 0.02;
  FlowSettings s;
  s.domain.hi = Vec3{1, 1, 1} * (side * spacing);
  s.domain.periodic = {true, true, true};
  s.time_step = 1e-6;
  s.skin = 5e-5;
  s.threads = threads;
  return FlowSimulation(std::move(p), materials, make_contact_law(models), make_pair_model(models),
                        {}, s);
}

void BM_FlowStep(benchmark::State& state, const std::string& model) {
  const int side = static_cast<int>(state.range(0));
  FlowSimulation sim = dense_packing(side, model, static_cast<int>(state.range(1)));
  for (auto _ : state) sim.step();
  state.counters["particle_steps_per_s"] = benchmark::Counter(
      static_cast<double>(sim.particles().size()) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
}

BENCHMARK_CAPTURE(BM_FlowStep, dry, std::string{"dry"})
    ->Args({22, 1})
    ->Args({22, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_FlowStep, easo, std::string{"easo"})
    ->Args({22, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_FlowStep, washino, std::string{"washino"})
    ->Args({22, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

/// side x side x layers spheres of the dense lattice on a floor at z = 0 (the bottom layer just
/// touching it, then pressed into it by gravity), periodic in x and y: the floor an analytic
/// plane, or (`cells` > 0) a mesh of cells x cells squares of two triangles each covering the
/// box, the same plane as triangles.
FlowSimulation bed_on_floor(int side, int layers, int cells) {
  const double spacing = 1.998 * radius;
  ParticleStore p;
  for (int z = 0; z < layers; ++z)
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x) {
        ParticleInit init;
        init.position = {(x + 0.5) * spacing, (y + 0.5) * spacing, radius + z * spacing};
        init.radius = radius;
        init.density = 2500.0;
        p.add(init);
      }
  MaterialPairTable materials({{2500.0, 1e7, 0.3}}, {{0.5}});
  materials.set_friction(0, 0, 0.5, 0.0);
  ModelSelection models;
  models.pair_model = "dry";
  FlowSettings s;
  const double length = side * spacing;
  s.domain.lo = {0, 0, -0.002};
  s.domain.hi = {length, length, layers * spacing + 0.002};
  s.domain.periodic = {true, true, false};
  s.time_step = 1e-6;
  s.skin = 5e-5;
  s.threads = 1;
  // The floor carries the bed, as in a run: without gravity its bottom layer would only touch
  // the floor, and the mesh's screen would pass it by.
  s.gravity = {0, 0, -9.81};
  Wall floor;
  floor.material = {2500.0, 1e7, 0.3};
  floor.friction = 0.5;
  if (cells == 0) {
    floor.shape = PlaneWall{};
  } else {
    std::vector<Vec3> vertices;
    std::vector<std::array<std::uint32_t, 3>> triangles;
    const double h = length / cells;
    for (int j = 0; j <= cells; ++j)
      for (int i = 0; i <= cells; ++i) vertices.push_back({i * h, j * h, 0.0});
    const auto at = [&](int i, int j) { return static_cast<std::uint32_t>(j * (cells + 1) + i); };
    for (int j = 0; j < cells; ++j)
      for (int i = 0; i < cells; ++i) {
        triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
        triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
      }
    floor.shape = make_mesh_wall(
        std::make_shared<const TriangleMesh>(std::move(vertices), std::move(triangles)));
  }
  return FlowSimulation(std::move(p), materials, make_contact_law(models), make_pair_model(models),
                        {floor}, s);
}

/// A 10 648-sphere bed (22 x 22 x 22) on its floor: range(0) = 0 for the plane, else the mesh's
/// cells per side (71: 10 082 triangles).
void BM_BedOnFloor(benchmark::State& state) {
  FlowSimulation sim = bed_on_floor(22, 22, static_cast<int>(state.range(0)));
  for (auto _ : state) sim.step();
  state.counters["particle_steps_per_s"] = benchmark::Counter(
      static_cast<double>(sim.particles().size()) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
}

BENCHMARK(BM_BedOnFloor)->Arg(0)->Arg(71)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_NeighborRebuild(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0));
  FlowSimulation sim = dense_packing(side, "dry", 1);
  sim.step();  // every contact now holds a history
  ParticleStore p = sim.particles();
  VerletList list = sim.neighbors();
  const double length = side * 1.998 * radius;
  const Domain domain{{0, 0, 0}, Vec3{1, 1, 1} * length, {true, true, true}};
  for (auto _ : state) list.build(p, domain, 0.0, 5e-5);
  state.counters["pairs"] = static_cast<double>(list.pair_count());
}

BENCHMARK(BM_NeighborRebuild)->Arg(22)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace pendular
