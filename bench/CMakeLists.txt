# Google Benchmark programs: they print figures, they never gate CI.
file(GLOB SMEAR_BENCHMARKS CONFIGURE_DEPENDS *_bench.cpp)
foreach(bench_source ${SMEAR_BENCHMARKS})
  get_filename_component(bench_name ${bench_source} NAME_WE)
  add_executable(${bench_name} ${bench_source})
  target_link_libraries(${bench_name} PRIVATE smear_anim smear_scene smear_render benchmark::benchmark smear_warnings)
  target_compile_definitions(${bench_name} PRIVATE SMEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${bench_name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endforeach()
