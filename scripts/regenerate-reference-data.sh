#!/usr/bin/env bash
# Rewrites the reference-data bank, tests/reference/*.json (CONTRIBUTING.md, "Reference data"),
# from the release build: builds pendular_reference_data, runs every case (or those named) and
# shows what changed. Unchanged physics rewrites the same bytes; review a change as its diff.
# Usage: scripts/regenerate-reference-data.sh [CASE...]
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset release > /dev/null
cmake --build --preset release --target pendular_reference_data > /dev/null
./build/release/tests/pendular_reference_data --write tests/reference "$@"
git status --short -- tests/reference
