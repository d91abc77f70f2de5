#pragma once
// Every key of a scenario file with its type, default and valid values, as the scenario's own
// readers ask for them (for `pendular run --help`): built-in scenarios that take every branch
// (each wall type and motion, each insertion method, stages, pours, each analysis kind) are
// read with the readers' key log on, so the list cannot drift from the code.
#include <string>
#include <vector>

#include "pendular/io/toml_reader.hpp"

namespace pendular {

/// The keys, by table (an array of tables as "wall[]"), each once.
std::vector<ReadKey> scenario_keys();

/// The list as `run --help` prints it.
std::string scenario_keys_help();

}  // namespace pendular
