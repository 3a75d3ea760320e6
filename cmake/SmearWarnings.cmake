# Warnings live on an INTERFACE target so every module opts in the same way
# and third-party headers (included as SYSTEM by their imported targets) stay
# quiet.
add_library(smear_warnings INTERFACE)
target_compile_options(smear_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
    -Woverloaded-virtual -Wnull-dereference -Wimplicit-fallthrough>)
if(SMEAR_WERROR)
  target_compile_options(smear_warnings INTERFACE -Werror)
endif()

# Sanitizers for the debug-asan preset: the whole suite runs under them.
option(SMEAR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(SMEAR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
