# Integration tests that drive the `smear` binary and the render regression
# suite. Module unit tests sit beside their sources under src/.
foreach(suite scene diff render figure robustness farm sequence startup)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()
