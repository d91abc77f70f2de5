#pragma once
// Outputs are written to a temporary file beside the target and renamed into place, so a reader
// (or a crash) never sees a half-written file.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

namespace pendular {

/// Creates `directory` (and its parents) if missing; throws RuntimeFailure naming it otherwise.
void create_output_directory(const std::filesystem::path& directory);

/// Why `directory` could not serve as an output directory (it is a file, or the nearest
/// existing folder above it is not a writable directory); empty if it can. Creates nothing: a
/// check before the run.
std::string output_directory_problem(const std::filesystem::path& directory);

/// Writes `contents` to `path` atomically; throws RuntimeFailure naming the path on failure.
void write_file_atomically(const std::filesystem::path& path, std::string_view contents);

/// Appends bytes to the file being written.
using ByteSink = std::function<void(const char* data, std::size_t size)>;

/// As above for large outputs (checkpoints): `produce` streams the contents into the sink, so
/// they never exist in memory as a whole; the file appears only once complete.
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(const ByteSink&)>& produce);

}  // namespace pendular
