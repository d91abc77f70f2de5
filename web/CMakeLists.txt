# The browser explorer (docs/web.md): the two-sphere collision engine compiled to WebAssembly with
# emscripten (Debian `emscripten`), and the page around it, as a static site in
# ${CMAKE_BINARY_DIR}/site that works offline. Configured by the top-level CMakeLists.txt when the
# toolchain is emscripten (`cmake --workflow --preset wasm`).
#
# The engine's rooms are compiled here from their sources rather than through src/CMakeLists.txt:
# that file finds GSL, SUNDIALS, OpenMP and MPI, which the browser build leaves out, and its
# rooms' libraries hold sources (the many-particle engine, fit, the ehl reference) that need them.
# The list below is the collision path: sweep_jobs → run_collision → Simulation.

# Debian's header-only libraries, seen through a folder of links: adding /usr/include itself
# would put the host's C library before emscripten's.
set(host_headers ${CMAKE_BINARY_DIR}/host-headers)
file(MAKE_DIRECTORY ${host_headers})
foreach(item IN ITEMS fmt toml++ nlohmann xxhash.h)
  if(NOT EXISTS /usr/include/${item})
    message(FATAL_ERROR "pendular web: /usr/include/${item} is missing; run scripts/install-deps.sh")
  endif()
  file(CREATE_LINK /usr/include/${item} ${host_headers}/${item} SYMBOLIC)
endforeach()

set(engine ${PROJECT_SOURCE_DIR}/src/pendular)
configure_file(${engine}/version.hpp.in ${CMAKE_BINARY_DIR}/generated/pendular/version.hpp @ONLY)

add_executable(pendular_engine_web
  src/web_api.cpp
  ${engine}/core/particle_store.cpp
  ${engine}/core/checksum.cpp
  ${engine}/core/atomic_file.cpp
  ${engine}/core/input_file.cpp
  ${engine}/core/output_lock.cpp
  ${engine}/core/pair_history.cpp
  ${engine}/core/process_group.cpp
  ${engine}/contact/material.cpp
  ${engine}/contact/contact_law.cpp
  ${engine}/liquid/pair_model.cpp
  ${engine}/io/toml_reader.cpp
  ${engine}/io/toml_text.cpp
  ${engine}/io/toml_guard.cpp
  ${engine}/io/options.cpp
  ${engine}/io/config.cpp
  ${engine}/io/csv_table.cpp
  ${engine}/setup/collision_spec.cpp
  ${engine}/setup/fitted_defaults.cpp
  ${engine}/setup/model_setup.cpp
  ${engine}/setup/time_step_safety.cpp
  ${engine}/engine/simulation.cpp
  ${engine}/engine/invariant_monitor.cpp
  ${engine}/experiments/collision.cpp
  src/ehl_unavailable.cpp
  ${engine}/experiments/sweep.cpp
  ${engine}/experiments/sweep_distribution.cpp
  ${engine}/experiments/sweep_journal.cpp
  ${engine}/experiments/sweep_output.cpp)
target_include_directories(pendular_engine_web PRIVATE
  ${PROJECT_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/generated ${host_headers})
target_compile_definitions(pendular_engine_web PRIVATE
  FMT_HEADER_ONLY=1 TOML_HEADER_ONLY=1 XXH_INLINE_ALL PENDULAR_HAVE_MPI=0)
# The native build's floating-point options (src/CMakeLists.txt), so that both builds evaluate
# every expression alike; WebAssembly's own exceptions, which cost nothing on the path that does
# not throw (emscripten's default, exceptions emulated in JavaScript, slows every call).
set(web_flags -fno-math-errno -ffp-contract=off -fwasm-exceptions)
target_compile_options(pendular_engine_web PRIVATE ${web_flags} -Wall -Wextra -Wno-unknown-pragmas)
target_link_options(pendular_engine_web PRIVATE
  -fwasm-exceptions --bind -sMODULARIZE=1 -sEXPORT_NAME=createPendularEngine -sALLOW_MEMORY_GROWTH=1
  -sENVIRONMENT=web,worker,node -sSINGLE_FILE=1 -sFILESYSTEM=1)
set_target_properties(pendular_engine_web PROPERTIES OUTPUT_NAME pendular-engine SUFFIX .js)

# The site: the page's files, the engine, the plotting library from npm (web/node_modules, put
# there by scripts/install-deps.sh from web/package-lock.json) and the paper's four cases.
set(site ${CMAKE_BINARY_DIR}/site)
set(page_files index.html style.css app.js worker.js plot.js state.js)
set(case_files stokes-cradle-ss-3000cp.toml stokes-cradle-ss-10000cp.toml
  stokes-cradle-cs-3000cp.toml stokes-cradle-cs-10000cp.toml)
set(uplot ${CMAKE_CURRENT_SOURCE_DIR}/node_modules/uplot/dist)
if(NOT EXISTS ${uplot}/uPlot.iife.min.js)
  message(FATAL_ERROR "pendular web: ${uplot}/uPlot.iife.min.js is missing; run "
    "scripts/install-deps.sh (npm ci in web/)")
endif()
list(TRANSFORM page_files PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/page/ OUTPUT_VARIABLE page_paths)
list(TRANSFORM case_files PREPEND ${PROJECT_SOURCE_DIR}/examples/ OUTPUT_VARIABLE case_paths)
add_custom_command(
  OUTPUT ${site}/index.html ${site}/engine-source.js ${site}/cases.js
  COMMAND ${CMAKE_COMMAND} -E make_directory ${site}/vendor
  COMMAND ${CMAKE_COMMAND} -E copy ${page_paths} ${site}/
  COMMAND ${CMAKE_COMMAND} -E copy ${uplot}/uPlot.iife.min.js ${uplot}/uPlot.min.css
    ${CMAKE_CURRENT_SOURCE_DIR}/node_modules/uplot/LICENSE ${site}/vendor/
  COMMAND node ${CMAKE_CURRENT_SOURCE_DIR}/tools/bundle-site.mjs
    --engine $<TARGET_FILE:pendular_engine_web> --out ${site} --cases ${case_paths}
  DEPENDS pendular_engine_web ${page_paths} ${case_paths} tools/bundle-site.mjs
  COMMENT "The explorer's static site in ${site}"
  VERBATIM)
add_custom_target(web_site ALL DEPENDS ${site}/index.html ${site}/engine-source.js ${site}/cases.js)
