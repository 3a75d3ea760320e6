# The `smear` binary: main.cpp plus one *_command.cpp per subcommand, each
# registering itself (see command.h).
file(GLOB SMEAR_CLI_SOURCES CONFIGURE_DEPENDS *.cpp)
list(FILTER SMEAR_CLI_SOURCES EXCLUDE REGEX "_test\\.cpp$")
add_executable(smear ${SMEAR_CLI_SOURCES})
target_compile_definitions(smear PRIVATE SMEAR_VERSION="${PROJECT_VERSION}")
target_link_libraries(smear PRIVATE smear_scene smear_image smear_render smear_figure smear_util
  CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json embree smear_warnings)
# OpenImageIO's version header only: the library is loaded on demand.
target_include_directories(smear PRIVATE ${OIIO_INCLUDE_DIRS})
add_dependencies(smear smear_oiio_plugin)
set_target_properties(smear PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
