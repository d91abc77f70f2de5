# libFuzzer targets (clang only): `cmake --preset fuzz && cmake --build --preset fuzz`, then
# scripts/fuzz.sh runs each for a bounded time on its seed corpus in tests/fuzz/corpus/.
set(PENDULAR_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
function(pendular_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE ${PENDULAR_FUZZ_FLAGS})
  target_link_options(${name} PRIVATE ${PENDULAR_FUZZ_FLAGS})
  target_link_libraries(${name} PRIVATE pendular_core)
endfunction()
pendular_fuzzer(fuzz_config)
pendular_fuzzer(fuzz_tracks)
pendular_fuzzer(fuzz_checkpoint)
target_compile_definitions(fuzz_checkpoint PRIVATE
  PENDULAR_FUZZ_SCENARIO="${CMAKE_CURRENT_SOURCE_DIR}/checkpoint-scenario.toml")
