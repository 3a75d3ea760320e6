# libsmear_oiio_plugin.so: the only code that links OpenImageIO, loaded with
# dlopen by image/oiio_plugin.cpp when a file is not OpenEXR. It sits beside
# the `smear` binary, where the loader looks first.
add_library(smear_oiio_plugin MODULE oiio_plugin.cpp)
target_include_directories(smear_oiio_plugin PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(smear_oiio_plugin PRIVATE PkgConfig::OIIO smear_warnings)
set_target_properties(smear_oiio_plugin PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
