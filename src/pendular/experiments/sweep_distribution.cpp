#include "pendular/experiments/sweep_distribution.hpp"

#include <cstdint>
#include <string>

#include "pendular/core/byte_packing.hpp"

namespace pendular {

namespace {

void pack_point(std::string& out, std::size_t job, const SweepPoint& p) {
  pack_value(out, static_cast<std::uint64_t>(job));
  pack_text(out, p.case_name);
  pack_text(out, p.model);
  for (const double v : {p.viscosity, p.film_thickness1, p.film_thickness2, p.speed, p.stokes,
                         p.restitution, p.rebound_time})
    pack_value(out, v);
  pack_value(out, p.outcome);
  pack_value(out, p.steps);
}

SweepPoint unpack_point(ByteReader& in) {
  SweepPoint p;
  p.case_name = in.text();
  p.model = in.text();
  for (double* v : {&p.viscosity, &p.film_thickness1, &p.film_thickness2, &p.speed, &p.stokes,
                    &p.restitution, &p.rebound_time})
    *v = in.value<double>();
  p.outcome = in.value<CollisionOutcome>();
  p.steps = in.value<std::uint64_t>();
  return p;
}

}  // namespace

std::vector<std::size_t> shared_job_order(const ProcessGroup& group,
                                          const std::vector<std::size_t>& order) {
  std::string bytes;
  if (group.is_root())
    for (const std::size_t job : order) pack_value(bytes, static_cast<std::uint64_t>(job));
  bytes = group.broadcast(std::move(bytes));
  std::vector<std::size_t> shared;
  ByteReader in(bytes);
  while (!in.at_end()) shared.push_back(in.value<std::uint64_t>());
  return shared;
}

void collect_sweep_points(const ProcessGroup& group, SweepRunResult& run, const SweepShare& mine) {
  std::string bytes;
  for (const std::size_t job : mine.finished) pack_point(bytes, job, *run.points[job]);
  for (const std::string& share : group.gather_results(bytes, mine.error, mine.error_job)) {
    ByteReader in(share);
    while (!in.at_end()) {
      const auto job = static_cast<std::size_t>(in.value<std::uint64_t>());
      run.points.at(job) = unpack_point(in);
    }
  }
}

}  // namespace pendular
