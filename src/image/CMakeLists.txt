# smear_image
file(GLOB SMEAR_IMAGE_SOURCES CONFIGURE_DEPENDS *.cpp)
list(FILTER SMEAR_IMAGE_SOURCES EXCLUDE REGEX "_test\\.cpp$")
add_library(smear_image STATIC ${SMEAR_IMAGE_SOURCES})
target_include_directories(smear_image PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(smear_image PUBLIC smear_util PkgConfig::OIIO OpenEXR::OpenEXR PRIVATE fmt::fmt nlohmann_json::nlohmann_json PkgConfig::CAIRO smear_warnings)

file(GLOB SMEAR_IMAGE_TESTS CONFIGURE_DEPENDS *_test.cpp)
foreach(test_source ${SMEAR_IMAGE_TESTS})
  get_filename_component(test_name ${test_source} NAME_WE)
  smear_add_test(NAME image_${test_name} SOURCES ${test_source} LIBS smear_image)
endforeach()
