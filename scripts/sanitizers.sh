#!/usr/bin/env bash
# The test suite built with AddressSanitizer + UndefinedBehaviorSanitizer (preset `asan`, clang,
# debug build, so the run-time invariant checks are on as well). Arguments go to ctest: none runs
# the whole suite; .ci/run passes a label selection, e.g. `scripts/sanitizers.sh -LE slow`.
# Where MPI is there, the sanitized program also runs the many-process checks on 2 processes
# (tests/mpi_runs.py), leak detection off: OpenMPI keeps its own allocations to the end.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset asan > /dev/null
cmake --build --preset asan
ctest --preset asan -j2 "$@"
if command -v mpiexec > /dev/null && ctest --preset asan -N -L mpi | grep -q "MPI\."; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ASAN_OPTIONS=detect_leaks=0
  python3 tests/mpi_runs.py mpiexec build/asan/apps/pendular 2 --oversubscribe \
    -x ASAN_OPTIONS=detect_leaks=0
fi
