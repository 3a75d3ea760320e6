# smear_gltf: glTF 2.0 import through Debian's tinygltf (a shared library).
# It fills the plain structs of scene/scene.h without calling smear_scene,
# which links this module for [[import]] tables.
file(GLOB SMEAR_GLTF_SOURCES CONFIGURE_DEPENDS *.cpp)
list(FILTER SMEAR_GLTF_SOURCES EXCLUDE REGEX "_test\\.cpp$")
add_library(smear_gltf STATIC ${SMEAR_GLTF_SOURCES})
target_include_directories(smear_gltf PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(smear_gltf PUBLIC smear_anim smear_util glm::glm TinyGLTF::TinyGLTF
  PRIVATE fmt::fmt smear_warnings)

file(GLOB SMEAR_GLTF_TESTS CONFIGURE_DEPENDS *_test.cpp)
foreach(test_source ${SMEAR_GLTF_TESTS})
  get_filename_component(test_name ${test_source} NAME_WE)
  smear_add_test(NAME gltf_${test_name} SOURCES ${test_source}
    LIBS smear_gltf smear_scene smear_render nlohmann_json::nlohmann_json)
endforeach()
# cli_test drives the smear binary.
if(TARGET gltf_cli_test)
  add_dependencies(gltf_cli_test smear)
endif()
