#pragma once
// A sweep shared over several processes (ProcessGroup): the root finds the points already
// recorded and says which are left; each process runs its share of them; the root collects
// every process's points, so that the table it writes is the one a single process writes.
#include <cstddef>
#include <exception>
#include <vector>

#include "pendular/core/process_group.hpp"
#include "pendular/experiments/sweep.hpp"

namespace pendular {

/// The jobs left to run, as the root found them (`order` on the root), on every process.
std::vector<std::size_t> shared_job_order(const ProcessGroup& group,
                                          const std::vector<std::size_t>& order);

/// What one process ran: the jobs it finished (their points in `run`), and the first failure
/// it met (`error`, of job `error_job`), if any.
struct SweepShare {
  std::vector<std::size_t> finished;
  std::exception_ptr error;
  std::size_t error_job = 0;
};

/// Collects every process's points into the root's `run` and shares the outcome: where any
/// process failed, every process throws the failure of the first job in the list that failed
/// (an InputError as one, a RuntimeFailure as a SharedFailure). A failure that is neither is
/// rethrown on its own process, which then ends them all.
void collect_sweep_points(const ProcessGroup& group, SweepRunResult& run, const SweepShare& mine);

}  // namespace pendular
