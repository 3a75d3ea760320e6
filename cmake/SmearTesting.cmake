# smear_add_test(NAME name SOURCES a.cpp ... LIBS target ... [LABELS l ...])
#
# One line per test, like fmt's test/CMakeLists.txt: a GoogleTest executable
# registered with CTest, test cases discovered so `ctest -R` can pick one.
include(GoogleTest)
function(smear_add_test)
  cmake_parse_arguments(ARG "" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT SMEAR_BUILD_TESTS)
    return()
  endif()
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main smear_warnings)
  target_compile_definitions(${ARG_NAME} PRIVATE
    SMEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SMEAR_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  gtest_discover_tests(${ARG_NAME}
    TEST_PREFIX "${ARG_NAME}."
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT}
    DISCOVERY_TIMEOUT 60)
endfunction()
