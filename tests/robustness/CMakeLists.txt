# The robustness suite (docs/robustness.md): hostile input and faults through
# the real binary, and the fuzz corpora and regressions replayed in the
# ordinary (and the ASan) build. Label "robustness".
smear_add_test(NAME robustness_test SOURCES robustness_test.cpp
  LIBS smear_image nlohmann_json::nlohmann_json LABELS robustness TIMEOUT 600)
add_dependencies(robustness_test smear)

# The fuzz targets (fuzz/*_fuzzer.cpp) replayed on their seed corpora and
# regressions through fuzz_replay_main.cpp: every input that ever crashed is
# checked by every ctest run, and under the debug-asan preset with ASan and
# UBSan, not only when scripts/fuzz.sh runs with clang. The track target
# needs clang's header-only FuzzedDataProvider (libclang-common-14-dev,
# installed with clang); it is copied into the build tree on its own so the
# rest of clang's builtin headers never shadow gcc's.
file(GLOB SMEAR_FUZZED_DATA_PROVIDER
  /usr/lib/llvm-*/lib/clang/*/include/fuzzer/FuzzedDataProvider.h)
set(SMEAR_FUZZ_TARGETS scene_loader obj gltf)
if(SMEAR_FUZZED_DATA_PROVIDER)
  list(GET SMEAR_FUZZED_DATA_PROVIDER 0 SMEAR_FUZZED_DATA_PROVIDER)
  configure_file(${SMEAR_FUZZED_DATA_PROVIDER}
    ${CMAKE_CURRENT_BINARY_DIR}/include/fuzzer/FuzzedDataProvider.h COPYONLY)
  list(APPEND SMEAR_FUZZ_TARGETS track)
else()
  message(STATUS "FuzzedDataProvider.h not found (install clang): no track fuzz replay test")
endif()
foreach(target ${SMEAR_FUZZ_TARGETS})
  add_executable(fuzz_replay_${target} fuzz_replay_main.cpp
    ${PROJECT_SOURCE_DIR}/fuzz/${target}_fuzzer.cpp)
  target_link_libraries(fuzz_replay_${target} PRIVATE smear_scene smear_gltf smear_anim smear_util
    fmt::fmt smear_warnings)
  target_include_directories(fuzz_replay_${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_include_directories(fuzz_replay_${target} SYSTEM PRIVATE
    ${CMAKE_CURRENT_BINARY_DIR}/include)
  target_compile_definitions(fuzz_replay_${target} PRIVATE
    SMEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set(inputs ${PROJECT_SOURCE_DIR}/fuzz/corpus/${target})
  if(EXISTS ${PROJECT_SOURCE_DIR}/fuzz/regressions/${target})
    list(APPEND inputs ${PROJECT_SOURCE_DIR}/fuzz/regressions/${target})
  endif()
  add_test(NAME fuzz_replay_${target} COMMAND fuzz_replay_${target} ${inputs})
  set_tests_properties(fuzz_replay_${target} PROPERTIES LABELS robustness TIMEOUT 300)
endforeach()
