#include <fmt/format.h>

#include <iostream>

#include "commands.hpp"
#include "pendular/contact/contact_law.hpp"
#include "pendular/io/options.hpp"
#include "pendular/liquid/pair_model.hpp"

namespace pendular::cli {

namespace {
void print_keys(std::string_view prefix) {
  for (const OptionSpec& s : option_table()) {
    if (!s.key.starts_with(prefix)) continue;
    std::cout << fmt::format("      {:<34} default {:<8} valid {}\n", s.key,
                             format_value(s.default_value), describe_valid(s));
  }
}

template <class Variant, std::size_t... I>
void print_alternatives(std::index_sequence<I...>) {
  ((std::cout << fmt::format("  {:<10} {}\n", std::variant_alternative_t<I, Variant>::name,
                             std::variant_alternative_t<I, Variant>::summary)),
   ...);
}

int run_models() {
  std::cout << "Pair models (model.name):\n";
  print_alternatives<AnyPairModel>(std::make_index_sequence<std::variant_size_v<AnyPairModel>>{});
  std::cout << "\nCapillary laws of easo/washino (model.capillary_law, docs/capillary-laws.md):\n";
  for (std::size_t k = 0; k < capillary_law_names.size(); ++k) {
    std::cout << fmt::format("  {:<12} {}\n", capillary_law_names[k], capillary_law_summaries[k]);
  }
  std::cout << "\nSolid contact laws (contact.model):\n";
  print_alternatives<AnyContactLaw>(std::make_index_sequence<std::variant_size_v<AnyContactLaw>>{});
  std::cout << "    parameters:\n";
  print_keys("contact.");
  return 0;
}
}  // namespace

Command add_models(CLI::App& app) {
  app.add_subcommand("models", "list the contact models and their parameters");
  return [] { return run_models(); };
}

}  // namespace pendular::cli
