include(GoogleTest)

# The reference-data bank (CONTRIBUTING.md, "Reference data"): its cases, shared by the tests
# and by pendular_reference_data, which writes tests/reference/
# (scripts/regenerate-reference-data.sh).
add_library(pendular_reference_cases STATIC reference_data_cases.cpp reference_data_format.cpp)
target_link_libraries(pendular_reference_cases PUBLIC pendular_core PRIVATE pendular_warnings)
add_executable(pendular_reference_data reference_data_main.cpp)
target_link_libraries(pendular_reference_data PRIVATE pendular_reference_cases pendular_warnings)

add_executable(pendular_tests
  test_dry_collision.cpp
  test_engine_symmetry.cpp
  test_config.cpp
  test_cli.cpp
  test_sweep.cpp
  test_wet_models.cpp
  test_tangential_viscous.cpp
  test_sweep_resume.cpp
  test_invariants.cpp
  test_properties.cpp
  test_track_analysis.cpp
  test_model_fit.cpp
  test_flow_engine.cpp
  test_cli_run.cpp
  test_insertion.cpp
  test_vtk_output.cpp
  test_capillary_laws.cpp
  test_liquid_conservation.cpp
  test_scenario_studies.cpp
  test_flow_scenarios.cpp
  test_scenario_examples.cpp
  test_wet_walls.cpp
  test_sliding_time_step.cpp
  test_scenario_overrides.cpp
  test_stages.cpp
  test_decomposed_flow.cpp
  test_materials.cpp
  test_toml_text.cpp
  test_pour.cpp
  test_wall_motion.cpp
  test_profile_flux.cpp
  test_wall_surface.cpp
  test_bridge_cache.cpp
  test_dry_contact_simd.cpp
  test_thread_buffers.cpp
  test_verlet_list.cpp
  test_permutation.cpp
  test_csv_reader.cpp
  test_nase_contact_simd.cpp
  test_model_parts.cpp
  test_reference_data.cpp
  test_pair_history.cpp
  test_process_group.cpp
  test_spatial_partition.cpp
  test_hostile_input.cpp
  test_ehl.cpp
  test_ehl_cli.cpp
  test_triangle_mesh.cpp
  test_mesh_walls.cpp
  test_mesh_corners.cpp
)
# toml++ as the program links it (its shared library, not header-only): a test that includes
# toml++ would otherwise compile the whole parser and formatter into the tests, under the
# sanitizers too, where toml++ 3.3's formatter casts a negative log10 to size_t in its column
# count (undefined behaviour inside the library, harmless to the text it writes).
target_link_libraries(pendular_tests PRIVATE pendular_reference_cases GTest::gtest_main pendular_gsl
  pendular_warnings tomlplusplus::tomlplusplus)
target_compile_definitions(pendular_tests PRIVATE
  PENDULAR_BINARY="$<TARGET_FILE:pendular>"
  PENDULAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(pendular_tests pendular)

# CTest labels (docs/hardening.md, "Test labels"):
#   unit     a fast test of code alone: parsing, data structures, bit-for-bit equality of two
#            code paths, thread and restart determinism, error messages
#   physics  asserts a physical result against theory or a reference (closed forms, conservation,
#            symmetry, published values, a known truth recovered)
#   cli      runs the `pendular` binary (test_support.hpp run_pendular/run_command)
#   slow     more than ~5 s in the release build (over 5 s in at least two of three runs of
#            `ctest --preset release -j2` on 2 shared cores); added to the test's other labels
#   web      the browser explorer: its WebAssembly build, its engine, the page in Chromium
#            (at the end of this file)
# Labels are given per test, and several files hold tests of more than one kind (test_sweep.cpp:
# unit Sweep.*, cli CliSweep.*), so the tests stay in one executable (one build, one link) and
# are discovered group by group: each pendular_test_group() call is a gtest_discover_tests() with
# a --gtest_filter and the group's LABELS. A test belongs to the FIRST group whose patterns match
# it (each filter excludes every earlier group's patterns), so the groups never overlap, and the
# last group, `*`, gives every test not named before the label unit: a new test is always
# registered and run; list it here if it is physics, cli or slow. NO_PRETTY_VALUES keeps the
# parameter values (a byte dump for a struct) out of the CTest names.
set(pendular_claimed_tests "")
set(pendular_test_labels_script "")
set(pendular_test_group_count 0)
function(pendular_test_group labels)
  list(JOIN ARGN ":" positive)
  set(filter "${positive}")
  if(pendular_claimed_tests)
    list(JOIN pendular_claimed_tests ":" negative)
    string(APPEND filter "-${negative}")
  endif()
  math(EXPR group "${pendular_test_group_count} + 1")
  # The labels are set by the script below, not by PROPERTIES: gtest_discover_tests (CMake 3.25)
  # splits a list value such as "physics;slow" into two arguments whatever the escaping.
  gtest_discover_tests(pendular_tests
    TEST_FILTER "${filter}"
    TEST_LIST pendular_tests_group_${group}
    NO_PRETTY_VALUES
    DISCOVERY_TIMEOUT 60)
  string(APPEND pendular_test_labels_script
    "if(pendular_tests_group_${group})\n"
    "  set_tests_properties(\${pendular_tests_group_${group}} PROPERTIES LABELS \"${labels}\")\n"
    "endif()\n")
  set(pendular_test_labels_script "${pendular_test_labels_script}" PARENT_SCOPE)
  set(pendular_test_group_count ${group} PARENT_SCOPE)
  set(pendular_claimed_tests ${pendular_claimed_tests} ${ARGN} PARENT_SCOPE)
endfunction()

# Slow first (so that, with no timing data yet, ctest -j2 starts the longest ones first).
pendular_test_group("physics;slow"
  EhlElastic.CriticalStokesNumberFallsWeaklyWithElasticity
  EhlElastic.RestitutionConvergesWithTheGridAndTheTolerance
  FlowLiquid.WashinoShearedBedConservesLiquidThroughShortages
  FlowLiquid.EasoShearedBedConservesLiquid
  ModelFit.AllModelsAreRankedByAic
  WetWalls.NaseModelsOnWetPlateAreTheConstantDashpot
  WetWalls.DavisOgOnWetPlateMatchesClosedFormWithRadiusAndMass)
pendular_test_group("cli;slow"
  ScenarioExamples.*
  CliRun.ShippedScenariosPassCheckAndRunBriefly
  SweepResume.InterruptedSweepResumesToTheSameTable
  NaseContactSimd.WetSettlingBedRunWritesTheSameFilesAsTheScalarLoop)

pendular_test_group("cli;physics;slow"
  MeshWall.ASphereRollingAcrossEdgesAndVerticesRollsAsOnThePlane
  Study.ADrumOfTrianglesHasTheAnalyticDrumsAngleOfRepose)

# Runs the binary and checks its result against theory.
pendular_test_group("cli;physics"
  MeshWall.*
  MeshCorner.*
  StokesCradleChain.ConservesMomentumAndFollowsDonahuesOrderOfOutcomes
  ObliqueCollision.NormalRestitutionIsTheHeadOnClosedFormAtTheNormalStokesNumber)
# In-process, in suites that are otherwise cli.
pendular_test_group("physics"
  AnalyzeCommand.ShippedExampleTracksAnalyseToTheirTruth)
pendular_test_group("cli"
  EhlCli.*
  Cli.*
  CliCheck.*
  Hostile*
  CliTimeStep.*
  CliRun.*
  *CliRunBadInput.*
  CliSweep.*
  SweepResume.*
  FitCommand.*
  AnalyzeCommand.*
  WetWallsCli.*
  Study.*
  Analysis.NeedsTheInsertionMethodItAnalyses
  ObliqueCollision.ShippedScenarioInSmall
  CapillaryLaws.SelectedThroughConfigAndListed
  Invariants.CollideCheckFlagRunsClean
  DryContactSimd.SettlingBedRunWritesTheSameFilesAsTheScalarLoop)
# Code checks in suites that are otherwise physics.
pendular_test_group("unit"
  CapillaryLaws.SeriesSineAndCosineAreWithinTwoUlpOfLibm
  CapillaryLaws.NamesRoundTripAndUnknownNameIsRefused
  CapillaryLaws.DefaultSelectionIsTheModelsOwnLaw
  DryCollision.RejectsTimeStepThatCannotResolveTheContact
  EngineSymmetry.PairStateIsKeyedByIdsNotOrder
  FlowLiquid.ShortageSharingIsDeterministicAcrossThreads
  TrackRoundTrip.GaussianNumbersArePortableAndNormal
  WetWalls.TimeStepCheckIncludesTheWallPairs)
pendular_test_group("physics"
  EhlKernel.*
  EhlFilm.*
  EhlRigid.*
  EhlElastic.*
  ReferenceData.*
  SlidingTimeStep.*
  *ModelParts.*
  ModelComposition.AnEasoBridgeFormsWhereTheFilmsTouchUnderAGapRebound
  *DryRestitution.*
  DryCollision.*
  EngineSymmetry.*
  CapillaryLaws.*
  BridgeCache.RabinovichExpandedFormEqualsThePublishedForm
  BridgeCache.FloorConstantsEqualTheClosedForms
  DavisModels.*
  NaseModels.*
  Liquid.*
  WetCollision.*
  AdaptiveStepping.*
  TangentialViscous.*
  Properties.*
  WetWalls.*
  FlowGas.*
  FlowTwoSpheres.*
  FlowWalls.*
  FlowBed.*
  FlowLiquid.*
  DecomposedFlow.*
  PlateWithHole.SmallSphereFallsThroughUntouched
  PlateWithHole.LargeSphereSettlesOnTheRim
  ModelFit.*
  TrackRoundTrip.*)
# Everything else: parsing, insertion, I/O, analyses of constructed states, the SIMD kernels and
# thread buffers against the scalar loop, neighbour lists, checkpoints.
pendular_test_group("unit" *)

# Read by ctest after the discovered tests (TEST_INCLUDE_FILES are included in order), when each
# group's names are in its TEST_LIST variable.
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/pendular_test_labels.cmake" "${pendular_test_labels_script}")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
  "${CMAKE_CURRENT_BINARY_DIR}/pendular_test_labels.cmake")

# Kills at random moments, flipped bytes and a full disk against the binary
# (docs/hardening.md, "Fault injection").
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME FaultInjection.KillsFlippedBytesAndAFullDiskLoseNothing
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/fault_injection.py
    $<TARGET_FILE:pendular> ${PROJECT_SOURCE_DIR})
set_tests_properties(FaultInjection.KillsFlippedBytesAndAFullDiskLoseNothing PROPERTIES
  LABELS "cli;slow" TIMEOUT 600)

# The program on 1, 2 and 4 processes under the MPI launcher against one process without it
# (docs/cli.md, "Several processes"): more processes than cores, and as root where CI runs.
# Every test under the launcher runs alone (RUN_SERIAL): its waiting processes yield their
# core (mpi_yield_when_idle), and Linux's scheduler since 6.6 (EEVDF) then runs them only when
# no other process wants the core, so a CPU-bound test beside them stalls them for as long as
# it runs (measured: 0.8 % of a core each beside two busy loops).
if(MPI_CXX_FOUND)
  foreach(processes 1 2 4)
    add_test(NAME MPI.SharedWorkEqualsOneProcessOn${processes}Processes
      COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/mpi_runs.py
        ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:pendular> ${processes} --oversubscribe)
    set_tests_properties(MPI.SharedWorkEqualsOneProcessOn${processes}Processes PROPERTIES
      LABELS "mpi;cli;slow" TIMEOUT 600 RUN_SERIAL TRUE)
  endforeach()
endif()

# A GoogleTest program with the main of mpi_test_main.cpp, run under the launcher on 1 to 4
# processes: more processes than cores (the waiting ones yield their core), as root where CI
# runs, and under the sanitizers without leak detection (OpenMPI keeps its own allocations to
# the end). Usage: pendular_mpi_test(PROGRAM TEST_NAME LABELS TIMEOUT LIBRARY SOURCE...).
function(pendular_mpi_test program name labels timeout library)
  add_executable(${program} ${ARGN} mpi_test_main.cpp)
  target_link_libraries(${program} PRIVATE ${library} GTest::gtest pendular_warnings)
  foreach(processes 1 2 3 4)
    add_test(NAME MPI.${name}On${processes}Processes
      COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${processes} --oversubscribe
        ${MPIEXEC_PREFLAGS} $<TARGET_FILE:${program}> ${MPIEXEC_POSTFLAGS})
    set_tests_properties(MPI.${name}On${processes}Processes PROPERTIES
      LABELS "${labels}" TIMEOUT ${timeout} RUN_SERIAL TRUE
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_mpi_yield_when_idle=1;ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  endforeach()
endfunction()

if(MPI_CXX_FOUND)
  # ProcessGroup's collectives and exchanges and SpatialPartition's cuts through Zoltan
  # (tests/mpi_core_test.cpp).
  pendular_mpi_test(pendular_mpi_core_test CoreCollectivesExchangesAndPartition "mpi;unit" 120
    pendular_base mpi_core_test.cpp)
  # The decomposed engine against the undivided engine (tests/mpi_flow_test.cpp).
  pendular_mpi_test(pendular_mpi_flow_test DecomposedFlowFollowsTheUndividedEngine
    "mpi;physics;slow" 600 pendular_core mpi_flow_test.cpp)
endif()

# `cmake --install` into a fresh prefix (docs/cli.md, "Installing"), the Python package too
# where it is built.
add_test(NAME Install.PutsTheProgramManPageExamplesAndDocsUnderThePrefix
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/install_tree.py
    ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR}
    $<$<BOOL:${pybind11_FOUND}>:${PENDULAR_PYTHON_INSTALL_DIR}>)

# The Python module's pytest suite (tests/python, docs/python.md), against the program beside
# it. Debian's python3-pytest; no cache or bytecode written into the source tree.
if(pybind11_FOUND)
  add_test(NAME Python.ModuleEqualsTheProgram
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
      ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(Python.ModuleEqualsTheProgram PROPERTIES
    LABELS "cli;physics"
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PENDULAR_CLI=$<TARGET_FILE:pendular>;PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 300)
endif()
set_tests_properties(Install.PutsTheProgramManPageExamplesAndDocsUnderThePrefix PROPERTIES
  LABELS "cli")

# The browser explorer (web/, docs/web.md): its WebAssembly build (the `wasm` workflow preset,
# into build/wasm), the engine there against this program to 1e-12, and the page driven in
# headless Chromium. Needs emscripten, node, chromium and web/node_modules (all from
# scripts/install-deps.sh).
find_program(PENDULAR_EMCC em++)
find_program(PENDULAR_NODE node)
find_program(PENDULAR_CHROMIUM NAMES chromium chromium-browser)
if(PENDULAR_EMCC AND PENDULAR_NODE AND PENDULAR_CHROMIUM
   AND EXISTS ${PROJECT_SOURCE_DIR}/web/node_modules/puppeteer-core)
  set(web_build ${PROJECT_SOURCE_DIR}/build/wasm)
  add_test(NAME Web.BuildsTheSite
    COMMAND ${CMAKE_COMMAND} --workflow --preset wasm
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(Web.BuildsTheSite PROPERTIES
    FIXTURES_SETUP web_site LABELS "web;slow" TIMEOUT 1200)
  add_test(NAME Web.EngineEqualsTheProgram
    COMMAND ${PENDULAR_NODE} ${PROJECT_SOURCE_DIR}/web/tests/same_numbers.mjs
      --engine ${web_build}/web/pendular-engine.js --cli $<TARGET_FILE:pendular>
      --examples ${PROJECT_SOURCE_DIR}/examples)
  add_test(NAME Web.ExplorerInHeadlessChromium
    COMMAND ${PENDULAR_NODE} ${PROJECT_SOURCE_DIR}/web/tests/browser.mjs
      --site ${web_build}/site --cli $<TARGET_FILE:pendular> --chromium ${PENDULAR_CHROMIUM}
      --out ${CMAKE_CURRENT_BINARY_DIR}/web-explorer)
  set_tests_properties(Web.EngineEqualsTheProgram Web.ExplorerInHeadlessChromium PROPERTIES
    FIXTURES_REQUIRED web_site LABELS "web;cli;slow" TIMEOUT 600)
else()
  message(STATUS "pendular: without the browser explorer's tests (they need em++, node, "
    "chromium and web/node_modules: scripts/install-deps.sh)")
endif()
