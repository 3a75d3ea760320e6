# smear_util: diagnostics with source positions, text helpers. Standard library + fmt.
file(GLOB SMEAR_UTIL_SOURCES CONFIGURE_DEPENDS *.cpp)
list(FILTER SMEAR_UTIL_SOURCES EXCLUDE REGEX "_test\\.cpp$")
add_library(smear_util STATIC ${SMEAR_UTIL_SOURCES})
target_include_directories(smear_util PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(smear_util PUBLIC fmt::fmt PRIVATE smear_warnings)

file(GLOB SMEAR_UTIL_TESTS CONFIGURE_DEPENDS *_test.cpp)
foreach(test_source ${SMEAR_UTIL_TESTS})
  get_filename_component(test_name ${test_source} NAME_WE)
  smear_add_test(NAME util_${test_name} SOURCES ${test_source} LIBS smear_util)
endforeach()
