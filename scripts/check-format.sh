#!/usr/bin/env bash
# clang-format check (style in .clang-format) of every C++ file git tracks under src/, apps/,
# tests/, bench/, python/ and web/src/, headers, the SIMD .inc fragments and version.hpp.in included; there is no
# third-party code in the tree. Any file that clang-format would change fails the check; fix it
# with `clang-format -i FILE`.
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <(git ls-files -- src apps tests bench python web/src |
  grep -E '\.(c|cc|cpp|cxx|h|hh|hpp|hxx|inc|ipp)(\.in)?$')
((${#files[@]})) || { echo "check-format: no C++ files found" >&2; exit 1; }
clang-format --dry-run -Werror "${files[@]}"
echo "clang-format: ${#files[@]} files clean"
