# smear_image
file(GLOB SMEAR_IMAGE_SOURCES CONFIGURE_DEPENDS *.cpp)
list(FILTER SMEAR_IMAGE_SOURCES EXCLUDE REGEX "_test\\.cpp$")
add_library(smear_image STATIC ${SMEAR_IMAGE_SOURCES})
target_include_directories(smear_image PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(smear_image PUBLIC smear_util OpenEXR::OpenEXR PRIVATE fmt::fmt nlohmann_json::nlohmann_json PkgConfig::CAIRO smear_warnings ${CMAKE_DL_LIBS})

# OpenImageIO only in a plugin loaded on demand (oiio_plugin.h): linked, it
# costs every smear start ~0.5 s and 130 MB. The build-tree path is the
# loader's last resort, for test programs outside bin/.
add_subdirectory(oiio_plugin)
add_dependencies(smear_image smear_oiio_plugin)
set_source_files_properties(oiio_plugin.cpp PROPERTIES COMPILE_DEFINITIONS
  "SMEAR_OIIO_PLUGIN_BUILD_PATH=\"$<TARGET_FILE:smear_oiio_plugin>\"")

file(GLOB SMEAR_IMAGE_TESTS CONFIGURE_DEPENDS *_test.cpp)
foreach(test_source ${SMEAR_IMAGE_TESTS})
  get_filename_component(test_name ${test_source} NAME_WE)
  smear_add_test(NAME image_${test_name} SOURCES ${test_source} LIBS smear_image)
endforeach()
# These read or write files with OpenImageIO itself, to check what other
# tools see.
foreach(test_name heatmap_test exr_compat_test)
  if(TARGET image_${test_name})
    target_link_libraries(image_${test_name} PRIVATE PkgConfig::OIIO)
  endif()
endforeach()
