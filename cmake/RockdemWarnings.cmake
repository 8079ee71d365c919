# Compiler settings applied to rockdem's own targets (not to third-party headers).
add_library(rockdem_options INTERFACE)
target_compile_options(rockdem_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion-null -Wnon-virtual-dtor -Wold-style-cast
  -Woverloaded-virtual -Wdouble-promotion -Wimplicit-fallthrough
  $<$<BOOL:${ROCKDEM_WERROR}>:-Werror>
  $<$<BOOL:${ROCKDEM_NATIVE}>:-march=native>
  $<$<CONFIG:Release>:-O3>
  # No code reads errno after a math call; without this flag std::sqrt may set it, which keeps the block
  # kernel (model/contact_lanes.h) from being vectorised ("statement clobbers memory").
  -fno-math-errno)
if(ROCKDEM_SANITIZE)
  target_compile_options(rockdem_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                   -fno-sanitize-recover=undefined)
  target_link_options(rockdem_options INTERFACE -fsanitize=address,undefined)
endif()

function(rockdem_target_defaults target)
  target_link_libraries(${target} PRIVATE rockdem_options)
endfunction()

# Scene-parser fuzzing: tests/fuzz/CMakeLists.txt builds its own small clang tree (libFuzzer needs clang);
# the CTest case robustness.fuzz_scene of this (gcc) tree configures, builds and runs it.
