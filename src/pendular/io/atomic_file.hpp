#pragma once
// Outputs are written to a temporary file beside the target and renamed into place, so a reader
// (or a crash) never sees a half-written file.
#include <filesystem>
#include <string_view>

namespace pendular {

/// Writes `contents` to `path` atomically; throws RuntimeFailure naming the path on failure.
void write_file_atomically(const std::filesystem::path& path, std::string_view contents);

}  // namespace pendular
