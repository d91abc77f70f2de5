#include "pendular/core/process_group.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <cstdlib>
#include <limits>
#include <string_view>

#include "pendular/core/byte_packing.hpp"
#include "pendular/core/error.hpp"

#if PENDULAR_HAVE_MPI
#include <mpi.h>
#endif

namespace pendular {

namespace {

ProcessGroup& mutable_world() noexcept {
  static ProcessGroup group;
  return group;
}

#if PENDULAR_HAVE_MPI
/// True where an MPI launcher started this process: OpenMPI's mpirun, or a PMI/PMIx launch
/// (srun --mpi=pmix, MPICH's hydra). A plain start leaves MPI alone.
bool started_by_mpi_launcher() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(name) != nullptr) return true;
  return false;
}

int checked_count(std::size_t bytes) {
  if (bytes > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw RuntimeFailure(
        fmt::format("a message of {} bytes between processes is too large", bytes));
  return static_cast<int>(bytes);
}
#endif

}  // namespace

const ProcessGroup& ProcessGroup::world() noexcept {
  return mutable_world();
}

const ProcessGroup& ProcessGroup::or_alone(const ProcessGroup* group) noexcept {
  static const ProcessGroup alone;
  return group != nullptr ? *group : alone;
}

std::string ProcessGroup::shared_failure_text(int exit_code, const std::string& message) {
  return fmt::format("{}\n{}", exit_code, message);
}

std::string ProcessGroup::failure_text(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const InputError& e) {
    return shared_failure_text(static_cast<int>(ExitCode::input_error), e.what());
  } catch (const SharedFailure& e) {
    return shared_failure_text(e.exit_code(), e.what());
  } catch (const RuntimeFailure& e) {
    return shared_failure_text(static_cast<int>(ExitCode::runtime_failure),
                               std::string{"error: "} + e.what());
  }
}

std::vector<std::string> ProcessGroup::gather_results(const std::string& result,
                                                      const std::exception_ptr& error,
                                                      std::size_t error_at) const {
  if (!distributed()) {
    if (error) std::rethrow_exception(error);
    return {result};
  }
  // Each process's message: the position of its failure (none: the largest), its outcome
  // text, then its result.
  std::string message;
  pack_value(message, static_cast<std::uint64_t>(
                          error ? error_at : std::numeric_limits<std::uint64_t>::max()));
  pack_text(message, error ? failure_text(error) : std::string{});
  message += result;
  std::vector<std::string> results = gather(message);
  std::string outcome = "0\n";
  std::uint64_t first_failed = std::numeric_limits<std::uint64_t>::max();
  for (std::string& r : results) {
    ByteReader in(r);
    const auto failed_at = in.value<std::uint64_t>();
    std::string text = in.text();
    if (!text.empty() && failed_at < first_failed) {
      first_failed = failed_at;
      outcome = std::move(text);
    }
    r.erase(0, r.size() - in.remaining());
  }
  (void)throw_if_failed(broadcast(outcome));
  return results;
}

int ProcessGroup::throw_if_failed(const std::string& outcome) {
  const std::size_t newline = outcome.find('\n');
  const int code = std::stoi(outcome.substr(0, newline));
  const std::string message = outcome.substr(newline + 1);
  if (message.empty()) return code;
  if (code == static_cast<int>(ExitCode::input_error)) throw InputError(message);
  throw SharedFailure(code, message);
}

std::vector<std::size_t> ProcessGroup::share_of(std::size_t count) const {
  std::vector<std::size_t> mine;
  for (auto k = static_cast<std::size_t>(rank_); k < count; k += static_cast<std::size_t>(size_))
    mine.push_back(k);
  return mine;
}

#if PENDULAR_HAVE_MPI

std::string ProcessGroup::broadcast(std::string text) const {
  if (!distributed()) return text;
  auto size = static_cast<std::uint64_t>(text.size());
  MPI_Bcast(&size, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
  text.resize(size);
  MPI_Bcast(text.data(), checked_count(size), MPI_CHAR, 0, MPI_COMM_WORLD);
  return text;
}

std::vector<std::string> ProcessGroup::gather(const std::string& text) const {
  if (!distributed()) return {text};
  const int mine = checked_count(text.size());
  std::vector<int> sizes(is_root() ? static_cast<std::size_t>(size_) : 0);
  MPI_Gather(&mine, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<int> offsets(sizes.size());
  std::size_t total = 0;
  for (std::size_t r = 0; r < sizes.size(); ++r) {
    offsets[r] = checked_count(total);
    total += static_cast<std::size_t>(sizes[r]);
  }
  std::string all(total, '\0');
  MPI_Gatherv(text.data(), mine, MPI_CHAR, all.data(), sizes.data(), offsets.data(), MPI_CHAR, 0,
              MPI_COMM_WORLD);
  std::vector<std::string> texts;
  for (std::size_t r = 0; r < sizes.size(); ++r)
    texts.push_back(
        all.substr(static_cast<std::size_t>(offsets[r]), static_cast<std::size_t>(sizes[r])));
  return texts;
}

void ProcessGroup::abort(int exit_code) const noexcept {
  if (distributed()) MPI_Abort(MPI_COMM_WORLD, exit_code);
  std::_Exit(exit_code);
}

ProcessSession::ProcessSession(int& argc, char**& argv) {
  if (!started_by_mpi_launcher()) return;
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  initialised_ = true;
  ProcessGroup& world = mutable_world();
  MPI_Comm_rank(MPI_COMM_WORLD, &world.rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &world.size_);
}

ProcessSession::~ProcessSession() {
  if (initialised_) MPI_Finalize();
}

#else  // a build without MPI: this process alone

namespace {
/// An environment variable as a positive count, or 0.
long count_from_environment(const char* name) {
  const char* value = std::getenv(name);
  if (value == nullptr) return 0;
  char* end = nullptr;
  const long count = std::strtol(value, &end, 10);
  return end != value && *end == '\0' && count > 0 ? count : 0;
}

/// How many processes the launcher says it started (1 where it does not say).
long launched_process_count() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const long n = count_from_environment(name); n > 0) return n;
  return 1;
}

}  // namespace

std::string ProcessGroup::broadcast(std::string text) const {
  return text;
}
std::vector<std::string> ProcessGroup::gather(const std::string& text) const {
  return {text};
}
void ProcessGroup::abort(int exit_code) const noexcept {
  std::_Exit(exit_code);
}

ProcessSession::ProcessSession(int& /*argc*/, char**& /*argv*/) {
  if (const long n = launched_process_count(); n > 1) {
    throw InputError(fmt::format(
        "error: started as {} processes, but this pendular was built without MPI, so each "
        "would run the whole command alone; run it as one process, or build with MPI "
        "(Debian libopenmpi-dev, CMake option PENDULAR_MPI)",
        n));
  }
}

ProcessSession::~ProcessSession() = default;

#endif

}  // namespace pendular
