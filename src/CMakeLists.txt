# GSL (Debian libgsl-dev): linear regression and the optimisers of `pendular fit`. From its
# static archive where the package has one: only `fit` uses it, and the shared library's
# relocated pages cost every run ~0.6 MB of resident memory (6 B per particle at 100 000).
set(pendular_library_suffixes ${CMAKE_FIND_LIBRARY_SUFFIXES})
list(PREPEND CMAKE_FIND_LIBRARY_SUFFIXES .a)
find_package(GSL REQUIRED)
set(CMAKE_FIND_LIBRARY_SUFFIXES ${pendular_library_suffixes})
# A shared object (the Python module) cannot take the archive's non-PIC code: a target with the
# property PENDULAR_SHARED_LIBRARIES links the shared libraries instead, chosen at its own link
# (SUNDIALS below likewise).
find_library(PENDULAR_GSL_SHARED_LIBRARY NAMES gsl)
find_library(PENDULAR_GSLCBLAS_SHARED_LIBRARY NAMES gslcblas)
add_library(pendular_gsl INTERFACE)
target_include_directories(pendular_gsl INTERFACE ${GSL_INCLUDE_DIRS})
target_link_libraries(pendular_gsl INTERFACE
  "$<IF:$<BOOL:$<TARGET_PROPERTY:PENDULAR_SHARED_LIBRARIES>>,${PENDULAR_GSL_SHARED_LIBRARY};${PENDULAR_GSLCBLAS_SHARED_LIBRARY},GSL::gsl>")
# SUNDIALS (Debian libsundials-dev): IDA integrates the elastohydrodynamic reference's
# differential-algebraic system (ehl/). Its archives for the program, as GSL's.
find_package(SUNDIALS 6 CONFIG REQUIRED COMPONENTS ida nvecserial sunmatrixdense sunlinsoldense)
add_library(pendular_sundials INTERFACE)
foreach(part IN ITEMS ida nvecserial sunmatrixdense sunlinsoldense generic)
  target_link_libraries(pendular_sundials INTERFACE
    "$<IF:$<BOOL:$<TARGET_PROPERTY:PENDULAR_SHARED_LIBRARIES>>,SUNDIALS::${part}_shared,SUNDIALS::${part}_static>")
endforeach()
# OpenMP (GCC's libgomp; Debian libomp-14-dev for Clang): the many-particle engine's threads.
find_package(OpenMP REQUIRED)

configure_file(pendular/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/pendular/version.hpp @ONLY)

# One static library per room of src/pendular/, each linked only to rooms of lower layers
# (ARCHITECTURE.md, "Layers"; scripts/check-layers.sh holds the includes to the same order, and a
# call into a higher library's code is, as a rule, an undefined reference at the link). PUBLIC
# where the room's headers include the other room's, PRIVATE where only its sources do. core/ is
# `pendular_base`; `pendular_core`, at the end, is all of them together, what apps/, tests/,
# bench/ and the fuzzers link.
function(pendular_room_library name)
  cmake_parse_arguments(PARSE_ARGV 1 room "" "" "SOURCES;PUBLIC;PRIVATE")
  add_library(${name} STATIC ${room_SOURCES})
  target_link_libraries(${name} PUBLIC ${room_PUBLIC} PRIVATE ${room_PRIVATE} pendular_warnings)
endfunction()

# core/
pendular_room_library(pendular_base
  SOURCES
    pendular/core/particle_store.cpp
    pendular/core/instruction_set.cpp
    pendular/core/atomic_file.cpp
    pendular/core/input_file.cpp
    pendular/core/checksum.cpp
    pendular/core/output_lock.cpp
    pendular/core/pair_history.cpp
    pendular/core/process_group.cpp
    pendular/core/spatial_partition.cpp
  PUBLIC fmt::fmt
  PRIVATE PkgConfig::xxhash
    $<$<BOOL:${MPI_CXX_FOUND}>:MPI::MPI_CXX> $<$<BOOL:${MPI_CXX_FOUND}>:Zoltan::zoltan>)
target_compile_definitions(pendular_base PRIVATE PENDULAR_HAVE_MPI=$<BOOL:${MPI_CXX_FOUND}>)
# Nothing reads errno after a math call; without it sqrt is one instruction and can be shared
# between the force laws of a pair.
# No contraction of a product and a sum into a fused multiply-add: results must not depend on
# whether the processor (or a function's target, as the AVX-512 kernel's) has FMA.
# Both PUBLIC, so every room (and whatever links pendular_core) compiles with them.
target_compile_options(pendular_base PUBLIC -fno-math-errno -ffp-contract=off)
target_include_directories(pendular_base PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_CURRENT_BINARY_DIR}/generated)

pendular_room_library(pendular_contact
  SOURCES
    pendular/contact/material.cpp
    pendular/contact/contact_law.cpp
  PUBLIC pendular_base)

pendular_room_library(pendular_liquid
  SOURCES pendular/liquid/pair_model.cpp
  PUBLIC pendular_contact)

pendular_room_library(pendular_force
  SOURCES
    pendular/force/dry_contact_simd.cpp
    pendular/force/nase_contact_simd.cpp
  PUBLIC pendular_liquid)

# The pair loops (neighbor/list_pair_loop.hpp) are OpenMP.
pendular_room_library(pendular_neighbor
  SOURCES pendular/neighbor/verlet_list.cpp
  PUBLIC pendular_force OpenMP::OpenMP_CXX)

pendular_room_library(pendular_walls
  SOURCES pendular/walls/wall.cpp pendular/walls/wall_surface.cpp pendular/walls/triangle_mesh.cpp
    pendular/walls/stl_file.cpp pendular/walls/triangle_grid.cpp
  PUBLIC pendular_contact)

pendular_room_library(pendular_integrate
  SOURCES pendular/integrate/verlet_passes_simd.cpp
  PUBLIC pendular_base)

# The elastohydrodynamic reference for binary collisions (docs/ehl.md).
pendular_room_library(pendular_ehl
  SOURCES
    pendular/ehl/radial_grid.cpp
    pendular/ehl/elastic_kernel.cpp
    pendular/ehl/film_equations.cpp
    pendular/ehl/ehl_collision.cpp
  PUBLIC pendular_base
  PRIVATE pendular_gsl pendular_sundials)

pendular_room_library(pendular_engine
  SOURCES
    pendular/engine/simulation.cpp
    pendular/engine/invariant_monitor.cpp
    pendular/engine/flow_simulation.cpp
    pendular/engine/flow_checkpoint.cpp
    pendular/engine/flow_changes.cpp
    pendular/engine/flow_distributed.cpp
    pendular/engine/halo.cpp
  PUBLIC pendular_neighbor pendular_walls pendular_integrate)

pendular_room_library(pendular_io
  SOURCES
    pendular/io/toml_reader.cpp
    pendular/io/toml_text.cpp
    pendular/io/toml_guard.cpp
    pendular/io/options.cpp
    pendular/io/config.cpp
    pendular/io/plot_support.cpp
    pendular/io/csv_table.cpp
    pendular/io/vtk_output.cpp
  PUBLIC pendular_base nlohmann_json::nlohmann_json
  PRIVATE pendular_liquid tomlplusplus::tomlplusplus)

pendular_room_library(pendular_setup
  SOURCES
    pendular/setup/collision_spec.cpp
    pendular/setup/fitted_defaults.cpp
    pendular/setup/model_setup.cpp
    pendular/setup/time_step_safety.cpp
  PUBLIC pendular_liquid
  PRIVATE pendular_io)

pendular_room_library(pendular_experiments
  SOURCES
    pendular/experiments/sweep_output.cpp
    pendular/experiments/sweep_journal.cpp
    pendular/experiments/sweep_distribution.cpp
    pendular/experiments/sweep_critical.cpp
    pendular/experiments/collision.cpp
    pendular/experiments/ehl_run.cpp
    pendular/experiments/sweep.cpp
    pendular/experiments/track_analysis.cpp
    pendular/experiments/track_synthesis.cpp
    pendular/experiments/fit_request.cpp
    pendular/experiments/model_fit.cpp
  PUBLIC pendular_setup pendular_io Threads::Threads
  PRIVATE pendular_engine pendular_ehl pendular_gsl)

pendular_room_library(pendular_scenario
  SOURCES
    pendular/scenario/scenario_spec.cpp
    pendular/scenario/stage_spec.cpp
    pendular/scenario/stage_change.cpp
    pendular/scenario/pour.cpp
    pendular/scenario/scenario_keys.cpp
    pendular/scenario/scenario_setup.cpp
    pendular/scenario/initial_state.cpp
    pendular/scenario/run_guard.cpp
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
    pendular/scenario/analysis_runout.cpp
    pendular/scenario/analysis_profile.cpp
    pendular/scenario/analysis_flux.cpp
    pendular/scenario/analysis_wall_load.cpp
    pendular/scenario/frame_output.cpp
    pendular/scenario/stage_progress.cpp
    pendular/scenario/insertion.cpp
  PUBLIC pendular_engine pendular_setup pendular_io
  PRIVATE tomlplusplus::tomlplusplus)

pendular_room_library(pendular_reports
  SOURCES
    pendular/reports/collision_output.cpp
    pendular/reports/plot.cpp
    pendular/reports/film_profile_plot.cpp
    pendular/reports/track_reader.cpp
    pendular/reports/track_request.cpp
    pendular/reports/analysis_output.cpp
    pendular/reports/analysis_plot.cpp
    pendular/reports/track_writer.cpp
    pendular/reports/fit_output.cpp
  PUBLIC pendular_experiments pendular_io)

# Everything above, for programs that use the whole engine.
add_library(pendular_core INTERFACE)
target_link_libraries(pendular_core INTERFACE pendular_reports pendular_scenario)
