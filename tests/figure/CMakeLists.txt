# `smear figure` driven through the real binary on the scenes in scenes/.
smear_add_test(NAME figure_cli_test SOURCES figure_cli_test.cpp LIBS smear_util)
add_dependencies(figure_cli_test smear)
# Each figure kind's SVG read back and checked against `smear sample` (and,
# for the rendered kinds, against `smear render`'s AOVs).
foreach(test figure_content_test figure_rendered_test)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${test}.cpp)
    smear_add_test(NAME ${test} SOURCES ${test}.cpp
                   LIBS smear_scene smear_image PkgConfig::CAIRO nlohmann_json::nlohmann_json)
    add_dependencies(${test} smear)
  endif()
endforeach()
