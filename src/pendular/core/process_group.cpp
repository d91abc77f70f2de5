#include "pendular/core/process_group.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <optional>
#include <stdexcept>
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

/// Refuses what exchange() cannot deliver: a peer that is no rank, a rank named twice (its two
/// messages could pair with the other's in either order), a message without its peer, and
/// where the receive sizes are given, a peer without its size.
void check_exchange(std::span<const int> peers, std::size_t sends, int size,
                    std::optional<std::size_t> receive_sizes = std::nullopt) {
  if (sends != peers.size())
    throw std::logic_error(fmt::format("exchange: {} messages for {} peers", sends, peers.size()));
  std::vector<bool> named(static_cast<std::size_t>(size), false);
  for (const int peer : peers) {
    if (peer < 0 || peer >= size)
      throw std::logic_error(fmt::format("exchange: peer {} of {} processes", peer, size));
    if (named[static_cast<std::size_t>(peer)])
      throw std::logic_error(fmt::format("exchange: peer {} named twice", peer));
    named[static_cast<std::size_t>(peer)] = true;
  }
  if (receive_sizes && *receive_sizes != peers.size())
    throw std::logic_error("exchange: one receive size per peer");
}

#if PENDULAR_HAVE_MPI
/// The largest of `values` taken in order: NaN where one is NaN (MPI_MAX leaves NaN to the
/// implementation), and of two equal values (0 and -0) the first.
double largest(std::span<const double> values) {
  double most = values.front();
  for (const double v : values) {
    if (std::isnan(v)) return v;
    if (v > most) most = v;
  }
  return most;
}

// Tags of exchange()'s two rounds and of gather()'s messages; nothing else in the program
// sends point to point.
constexpr int exchange_size_tag = 1;
constexpr int exchange_bytes_tag = 2;
constexpr int gather_bytes_tag = 3;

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

/// Where each of messages of `sizes` bytes starts when they are laid end to end, and (last) the
/// end of the last; refused past INT_MAX bytes in all, which MPI cannot address.
std::vector<int> offsets_of(const std::vector<int>& sizes) {
  std::vector<int> offsets(sizes.size() + 1, 0);
  std::size_t total = 0;
  for (std::size_t r = 0; r < sizes.size(); ++r) {
    offsets[r] = checked_count(total);
    total += static_cast<std::size_t>(sizes[r]);
  }
  offsets.back() = checked_count(total);
  return offsets;
}

/// The messages laid end to end in `all`, split again.
std::vector<std::string> split(const std::string& all, const std::vector<int>& offsets) {
  std::vector<std::string> parts;
  for (std::size_t r = 0; r + 1 < offsets.size(); ++r)
    parts.push_back(all.substr(static_cast<std::size_t>(offsets[r]),
                               static_cast<std::size_t>(offsets[r + 1] - offsets[r])));
  return parts;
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

std::vector<std::string> ProcessGroup::exchange(std::span<const int> peers,
                                                const std::vector<std::string>& sends,
                                                std::span<const std::size_t> receive_sizes) const {
  std::vector<std::string> receives;
  exchange(peers, sends, receive_sizes, receives);
  return receives;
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
  // Each message straight into a string of its own, not into one buffer of them all that
  // would then be copied apart (MPI_Gatherv): the root holds the messages once, not twice,
  // and their sum may pass 2 GiB.
  if (!is_root()) {
    if (mine > 0) MPI_Send(text.data(), mine, MPI_CHAR, 0, gather_bytes_tag, MPI_COMM_WORLD);
    return {};
  }
  std::vector<std::string> parts(static_cast<std::size_t>(size_));
  std::vector<MPI_Request> requests;
  requests.reserve(parts.size());
  for (std::size_t r = 1; r < parts.size(); ++r) {
    parts[r].resize(static_cast<std::size_t>(sizes[r]));
    if (sizes[r] > 0) {
      MPI_Irecv(parts[r].data(), sizes[r], MPI_CHAR, static_cast<int>(r), gather_bytes_tag,
                MPI_COMM_WORLD, &requests.emplace_back());
    }
  }
  parts.front() = text;
  MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
  return parts;
}

std::string ProcessGroup::scatter(const std::vector<std::string>& parts) const {
  if (is_root() && parts.size() != static_cast<std::size_t>(size_))
    throw std::logic_error("scatter: the root gives one part per process");
  if (!distributed()) return parts.front();
  std::vector<int> sizes;
  std::string all;
  if (is_root()) {
    for (const std::string& part : parts) {
      sizes.push_back(checked_count(part.size()));
      all += part;
    }
  }
  int mine = 0;
  MPI_Scatter(sizes.data(), 1, MPI_INT, &mine, 1, MPI_INT, 0, MPI_COMM_WORLD);
  const std::vector<int> offsets = is_root() ? offsets_of(sizes) : std::vector<int>{};
  std::string part(static_cast<std::size_t>(mine), '\0');
  MPI_Scatterv(all.data(), sizes.data(), offsets.data(), MPI_CHAR, part.data(), mine, MPI_CHAR, 0,
               MPI_COMM_WORLD);
  return part;
}

std::vector<std::string> ProcessGroup::all_gather(const std::string& bytes) const {
  if (!distributed()) return {bytes};
  const int mine = checked_count(bytes.size());
  std::vector<int> sizes(static_cast<std::size_t>(size_));
  MPI_Allgather(&mine, 1, MPI_INT, sizes.data(), 1, MPI_INT, MPI_COMM_WORLD);
  const std::vector<int> offsets = offsets_of(sizes);
  std::string all(static_cast<std::size_t>(offsets.back()), '\0');
  MPI_Allgatherv(bytes.data(), mine, MPI_CHAR, all.data(), sizes.data(), offsets.data(), MPI_CHAR,
                 MPI_COMM_WORLD);
  return split(all, offsets);
}

void ProcessGroup::sum_in_place(std::span<double> values) const {
  if (!distributed()) return;
  (void)checked_count(values.size() * sizeof(double));
  const auto count = static_cast<int>(values.size());
  std::vector<double> all(values.size() * static_cast<std::size_t>(size_));
  MPI_Allgather(values.data(), count, MPI_DOUBLE, all.data(), count, MPI_DOUBLE, MPI_COMM_WORLD);
  // Rank 0's values, then rank 1's added, ...: the same additions in the same order everywhere.
  std::copy_n(all.begin(), values.size(), values.begin());
  for (std::size_t r = 1; r < static_cast<std::size_t>(size_); ++r)
    for (std::size_t i = 0; i < values.size(); ++i) values[i] += all[r * values.size() + i];
}

void ProcessGroup::sum_in_place(std::span<std::uint64_t> values) const {
  if (!distributed()) return;
  (void)checked_count(values.size() * sizeof(std::uint64_t));
  const auto count = static_cast<int>(values.size());
  MPI_Allreduce(MPI_IN_PLACE, values.data(), count, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
}

double ProcessGroup::max(double value) const {
  if (!distributed()) return value;
  std::vector<double> all(static_cast<std::size_t>(size_));
  MPI_Allgather(&value, 1, MPI_DOUBLE, all.data(), 1, MPI_DOUBLE, MPI_COMM_WORLD);
  return largest(all);
}

bool ProcessGroup::any(bool value) const {
  if (!distributed()) return value;
  int flag = value ? 1 : 0;
  MPI_Allreduce(MPI_IN_PLACE, &flag, 1, MPI_INT, MPI_LOR, MPI_COMM_WORLD);
  return flag != 0;
}

std::vector<std::string> ProcessGroup::exchange(std::span<const int> peers,
                                                const std::vector<std::string>& sends) const {
  check_exchange(peers, sends.size(), size_);
  if (!distributed()) return sends;  // the one peer there can be is this process
  // A message MPI cannot count is refused before anything is sent.
  for (const std::string& bytes : sends) (void)checked_count(bytes.size());
  // The sizes first, so that each receive can be given its buffer; then the bytes.
  std::vector<std::uint64_t> sizes_out(peers.size());
  std::vector<std::uint64_t> sizes_in(peers.size());
  std::vector<MPI_Request> requests;
  requests.reserve(2 * peers.size());
  for (std::size_t k = 0; k < peers.size(); ++k) {
    if (peers[k] == rank_) {
      sizes_in[k] = sends[k].size();
      continue;
    }
    sizes_out[k] = sends[k].size();
    MPI_Irecv(&sizes_in[k], 1, MPI_UINT64_T, peers[k], exchange_size_tag, MPI_COMM_WORLD,
              &requests.emplace_back());
    MPI_Isend(&sizes_out[k], 1, MPI_UINT64_T, peers[k], exchange_size_tag, MPI_COMM_WORLD,
              &requests.emplace_back());
  }
  MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
  const std::vector<std::size_t> receive_sizes(sizes_in.begin(), sizes_in.end());
  return exchange(peers, sends, receive_sizes);
}

void ProcessGroup::exchange(std::span<const int> peers, const std::vector<std::string>& sends,
                            std::span<const std::size_t> receive_sizes,
                            std::vector<std::string>& receives) const {
  check_exchange(peers, sends.size(), size_, receive_sizes.size());
  receives.resize(peers.size());
  if (!distributed()) {  // the one peer there can be is this process
    if (!peers.empty()) receives.front() = sends.front();
    return;
  }
  for (const std::string& bytes : sends) (void)checked_count(bytes.size());
  std::vector<MPI_Request> requests;
  requests.reserve(2 * peers.size());
  for (std::size_t k = 0; k < peers.size(); ++k) {
    if (peers[k] == rank_) {
      receives[k] = sends[k];
      continue;
    }
    receives[k].resize(receive_sizes[k]);
    if (receive_sizes[k] > 0) {
      MPI_Irecv(receives[k].data(), checked_count(receive_sizes[k]), MPI_CHAR, peers[k],
                exchange_bytes_tag, MPI_COMM_WORLD, &requests.emplace_back());
    }
    if (!sends[k].empty())
      MPI_Isend(sends[k].data(), static_cast<int>(sends[k].size()), MPI_CHAR, peers[k],
                exchange_bytes_tag, MPI_COMM_WORLD, &requests.emplace_back());
  }
  MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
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
std::string ProcessGroup::scatter(const std::vector<std::string>& parts) const {
  if (parts.size() != 1) throw std::logic_error("scatter: the root gives one part per process");
  return parts.front();
}
std::vector<std::string> ProcessGroup::all_gather(const std::string& bytes) const {
  return {bytes};
}
void ProcessGroup::sum_in_place(std::span<double> /*values*/) const {}
void ProcessGroup::sum_in_place(std::span<std::uint64_t> /*values*/) const {}
double ProcessGroup::max(double value) const {
  return value;
}
bool ProcessGroup::any(bool value) const {
  return value;
}
std::vector<std::string> ProcessGroup::exchange(std::span<const int> peers,
                                                const std::vector<std::string>& sends) const {
  check_exchange(peers, sends.size(), size_);
  return sends;  // the one peer there can be is this process
}
void ProcessGroup::exchange(std::span<const int> peers, const std::vector<std::string>& sends,
                            std::span<const std::size_t> receive_sizes,
                            std::vector<std::string>& receives) const {
  check_exchange(peers, sends.size(), size_, receive_sizes.size());
  receives = sends;  // the one peer there can be is this process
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
