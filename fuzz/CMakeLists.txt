# libFuzzer targets (see cmake/SmearFuzzing.cmake and scripts/fuzz.sh).
# Seed corpora are in corpus/<target>/, inputs that once crashed in
# regressions/<target>/ (scripts/fuzz.sh replays them before fuzzing).
foreach(target scene_loader obj track gltf)
  add_executable(${target}_fuzzer ${target}_fuzzer.cpp)
  target_link_libraries(${target}_fuzzer PRIVATE smear_scene smear_gltf smear_anim smear_util
    fmt::fmt smear_warnings)
  target_include_directories(${target}_fuzzer PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${target}_fuzzer PRIVATE SMEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(${target}_fuzzer PRIVATE -fsanitize=fuzzer)
  set_target_properties(${target}_fuzzer PROPERTIES RUNTIME_OUTPUT_DIRECTORY
    ${PROJECT_BINARY_DIR}/fuzz)
endforeach()
