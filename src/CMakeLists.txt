# GSL (Debian libgsl-dev): linear regression and the optimisers of `pendular fit`. From its
# static archive where the package has one: only `fit` uses it, and the shared library's
# relocated pages cost every run ~0.6 MB of resident memory (6 B per particle at 100 000).
set(pendular_library_suffixes ${CMAKE_FIND_LIBRARY_SUFFIXES})
list(PREPEND CMAKE_FIND_LIBRARY_SUFFIXES .a)
find_package(GSL REQUIRED)
set(CMAKE_FIND_LIBRARY_SUFFIXES ${pendular_library_suffixes})
# OpenMP (GCC's libgomp; Debian libomp-14-dev for Clang): the many-particle engine's threads.
find_package(OpenMP REQUIRED)

configure_file(pendular/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/pendular/version.hpp @ONLY)

add_library(pendular_core
  pendular/core/particle_store.cpp
  pendular/core/instruction_set.cpp
  pendular/contact/material.cpp
  pendular/contact/contact_law.cpp
  pendular/liquid/pair_model.cpp
  pendular/engine/simulation.cpp
  pendular/engine/invariant_monitor.cpp
  pendular/engine/flow_simulation.cpp
  pendular/force/dry_contact_simd.cpp
  pendular/force/nase_contact_simd.cpp
  pendular/integrate/verlet_passes_simd.cpp
  pendular/engine/flow_checkpoint.cpp
  pendular/neighbor/verlet_list.cpp
  pendular/walls/wall.cpp
  pendular/io/toml_reader.cpp
  pendular/scenario/scenario_spec.cpp
  pendular/scenario/scenario_setup.cpp
  pendular/scenario/scenario_run.cpp
  pendular/scenario/analysis.cpp
  pendular/scenario/analysis_table.cpp
  pendular/scenario/analysis_plot.cpp
  pendular/scenario/study_run.cpp
  pendular/scenario/few_body_layout.cpp
  pendular/scenario/analysis_support.cpp
  pendular/scenario/analysis_chain_outcome.cpp
  pendular/scenario/analysis_restitution.cpp
  pendular/scenario/analysis_discharge.cpp
  pendular/scenario/analysis_repose_angle.cpp
  pendular/io/options.cpp
  pendular/io/config.cpp
  pendular/core/atomic_file.cpp
  pendular/reports/collision_output.cpp
  pendular/experiments/sweep_output.cpp
  pendular/experiments/sweep_journal.cpp
  pendular/io/plot_support.cpp
  pendular/reports/plot.cpp
  pendular/setup/collision_spec.cpp
  pendular/setup/model_setup.cpp
  pendular/experiments/collision.cpp
  pendular/setup/time_step_safety.cpp
  pendular/experiments/sweep.cpp
  pendular/io/csv_table.cpp
  pendular/reports/track_reader.cpp
  pendular/experiments/track_analysis.cpp
  pendular/experiments/track_synthesis.cpp
  pendular/experiments/model_fit.cpp
  pendular/reports/analysis_output.cpp
  pendular/reports/analysis_plot.cpp
  pendular/reports/track_writer.cpp
  pendular/reports/fit_output.cpp
  pendular/scenario/insertion.cpp
  pendular/io/vtk_output.cpp
)
# Nothing reads errno after a math call; without it sqrt is one instruction and can be shared
# between the force laws of a pair.
# No contraction of a product and a sum into a fused multiply-add: results must not depend on
# whether the processor (or a function's target, as the AVX-512 kernel's) has FMA.
target_compile_options(pendular_core PUBLIC -fno-math-errno -ffp-contract=off)
target_include_directories(pendular_core PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(pendular_core
  PUBLIC fmt::fmt nlohmann_json::nlohmann_json Threads::Threads OpenMP::OpenMP_CXX
  PRIVATE tomlplusplus::tomlplusplus GSL::gsl pendular_warnings)
