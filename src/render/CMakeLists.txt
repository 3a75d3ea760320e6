# smear_render
file(GLOB SMEAR_RENDER_SOURCES CONFIGURE_DEPENDS *.cpp)
list(FILTER SMEAR_RENDER_SOURCES EXCLUDE REGEX "_test\\.cpp$")
add_library(smear_render STATIC ${SMEAR_RENDER_SOURCES})
target_include_directories(smear_render PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(smear_render PUBLIC smear_util smear_scene smear_image smear_anim embree TBB::tbb PRIVATE fmt::fmt smear_warnings)

file(GLOB SMEAR_RENDER_TESTS CONFIGURE_DEPENDS *_test.cpp)
foreach(test_source ${SMEAR_RENDER_TESTS})
  get_filename_component(test_name ${test_source} NAME_WE)
  smear_add_test(NAME render_${test_name} SOURCES ${test_source} LIBS smear_render)
endforeach()
# Writes its test maps with OpenImageIO (there is no test target when
# SMEAR_BUILD_TESTS is off, as in the fuzz build).
if(TARGET render_lights_test)
  target_link_libraries(render_lights_test PRIVATE PkgConfig::OIIO)
endif()
