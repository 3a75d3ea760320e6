# smear_scene
file(GLOB SMEAR_SCENE_SOURCES CONFIGURE_DEPENDS *.cpp)
list(FILTER SMEAR_SCENE_SOURCES EXCLUDE REGEX "_test\\.cpp$")
add_library(smear_scene STATIC ${SMEAR_SCENE_SOURCES})
target_include_directories(smear_scene PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(smear_scene PUBLIC smear_util smear_anim glm::glm PRIVATE tomlplusplus::tomlplusplus tinyobjloader::tinyobjloader smear_gltf fmt::fmt smear_warnings)

file(GLOB SMEAR_SCENE_TESTS CONFIGURE_DEPENDS *_test.cpp)
foreach(test_source ${SMEAR_SCENE_TESTS})
  get_filename_component(test_name ${test_source} NAME_WE)
  smear_add_test(NAME scene_${test_name} SOURCES ${test_source} LIBS smear_scene)
endforeach()
