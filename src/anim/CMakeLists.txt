# smear_anim: the interpolator. Depends on GLM and the standard library only.
file(GLOB SMEAR_ANIM_SOURCES CONFIGURE_DEPENDS *.cpp)
list(FILTER SMEAR_ANIM_SOURCES EXCLUDE REGEX "_test\\.cpp$")
add_library(smear_anim STATIC ${SMEAR_ANIM_SOURCES})
target_include_directories(smear_anim PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(smear_anim PUBLIC glm::glm PRIVATE smear_warnings)
# GLM's quaternion functions want these; radians everywhere in code.
target_compile_definitions(smear_anim PUBLIC GLM_FORCE_SILENT_WARNINGS GLM_ENABLE_EXPERIMENTAL)

file(GLOB SMEAR_ANIM_TESTS CONFIGURE_DEPENDS *_test.cpp)
foreach(test_source ${SMEAR_ANIM_TESTS})
  get_filename_component(test_name ${test_source} NAME_WE)
  smear_add_test(NAME anim_${test_name} SOURCES ${test_source} LIBS smear_anim)
endforeach()
