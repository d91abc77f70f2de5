#pragma once
// Outputs are written to a temporary file beside the target and renamed into place, so a reader
// (or a crash) never sees a half-written file.
#include <filesystem>
#include <string_view>

namespace pendular {

/// Creates `directory` (and its parents) if missing; throws RuntimeFailure naming it otherwise.
void create_output_directory(const std::filesystem::path& directory);

/// Writes `contents` to `path` atomically; throws RuntimeFailure naming the path on failure.
void write_file_atomically(const std::filesystem::path& path, std::string_view contents);

}  // namespace pendular
