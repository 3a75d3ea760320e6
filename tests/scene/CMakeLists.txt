# Integration tests of the scene format and the `smear validate` / `smear
# sample` commands. They run ${SMEAR_BINARY_DIR}/bin/smear, so they depend on it.
foreach(name examples sample)
  smear_add_test(NAME scene_${name}_test SOURCES ${name}_test.cpp
    LIBS smear_scene nlohmann_json::nlohmann_json)
  add_dependencies(scene_${name}_test smear)
endforeach()
