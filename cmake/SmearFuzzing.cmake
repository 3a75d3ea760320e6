# libFuzzer targets (fuzz/). Configure a separate build folder with clang:
#   CC=clang CXX=clang++ cmake -S . -B build/fuzz -G Ninja -DSMEAR_BUILD_FUZZERS=ON \
#     -DSMEAR_BUILD_TESTS=OFF -DSMEAR_BUILD_BENCHMARKS=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo
# scripts/fuzz.sh does this and runs every target.
#
# Every library is compiled with coverage instrumentation (fuzzer-no-link) and
# ASan+UBSan so the fuzzer sees the branches inside the loader, not only the
# entry point; the fuzz executables link libFuzzer's main.
option(SMEAR_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang only)" OFF)
if(SMEAR_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SMEAR_BUILD_FUZZERS needs clang (libFuzzer): configure with "
                        "CC=clang CXX=clang++ in a fresh build folder such as build/fuzz")
  endif()
  if(SMEAR_SANITIZE)
    message(FATAL_ERROR "SMEAR_BUILD_FUZZERS already enables ASan+UBSan; leave SMEAR_SANITIZE off")
  endif()
  # UBSan findings must stop the run (and so fail scripts/fuzz.sh), not just print.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
