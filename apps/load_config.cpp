#include "commands.hpp"

namespace pendular::cli {

Config load_config(const std::optional<std::string>& file,
                   const std::vector<std::string>& overrides) {
  Config config = file ? Config::load(*file) : Config::defaults();
  for (const std::string& assignment : overrides) config.apply_override(assignment);
  config.validate();
  return config;
}

}  // namespace pendular::cli
