# smear_figure: teaching figures drawn with cairo (SVG, PDF, PNG).
file(GLOB SMEAR_FIGURE_SOURCES CONFIGURE_DEPENDS *.cpp)
list(FILTER SMEAR_FIGURE_SOURCES EXCLUDE REGEX "_test\\.cpp$")
add_library(smear_figure STATIC ${SMEAR_FIGURE_SOURCES})
target_include_directories(smear_figure PUBLIC ${PROJECT_SOURCE_DIR}/src)
# smear_render: the strobe and motion figures render the scene.
target_link_libraries(smear_figure PUBLIC smear_util smear_anim smear_scene smear_render PkgConfig::CAIRO PRIVATE fmt::fmt smear_warnings)

file(GLOB SMEAR_FIGURE_TESTS CONFIGURE_DEPENDS *_test.cpp)
foreach(test_source ${SMEAR_FIGURE_TESTS})
  get_filename_component(test_name ${test_source} NAME_WE)
  smear_add_test(NAME figure_${test_name} SOURCES ${test_source} LIBS smear_figure)
endforeach()
