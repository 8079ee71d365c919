# Compiler settings applied to rockdem's own targets (not to third-party headers).
add_library(rockdem_options INTERFACE)
target_compile_options(rockdem_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion-null -Wnon-virtual-dtor -Wold-style-cast
  -Woverloaded-virtual -Wdouble-promotion -Wimplicit-fallthrough
  $<$<BOOL:${ROCKDEM_WERROR}>:-Werror>
  $<$<BOOL:${ROCKDEM_NATIVE}>:-march=native>
  $<$<CONFIG:Release>:-O3>)
if(ROCKDEM_SANITIZE)
  target_compile_options(rockdem_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                   -fno-sanitize-recover=undefined)
  target_link_options(rockdem_options INTERFACE -fsanitize=address,undefined)
endif()

function(rockdem_target_defaults target)
  target_link_libraries(${target} PRIVATE rockdem_options)
endfunction()

# Scene-parser fuzzing (tests/fuzz): libFuzzer needs clang. Configure a separate tree, e.g.
#   CC=clang CXX=clang++ cmake -B build/fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DROCKDEM_FUZZ=ON -DROCKDEM_SANITIZE=ON -DROCKDEM_WITH_FEM=OFF
# (RelWithDebInfo: NDEBUG as shipped; toml++ asserts on some malformed keys that its release path reports as parse errors)
# Everything is then instrumented for coverage (fuzzer-no-link); only the fuzz target links libFuzzer.
option(ROCKDEM_FUZZ "Build the libFuzzer scene-parser harness (needs clang)" OFF)
if(ROCKDEM_FUZZ)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    target_compile_options(rockdem_options INTERFACE -fsanitize=fuzzer-no-link)
  else()
    message(STATUS "ROCKDEM_FUZZ: the compiler is ${CMAKE_CXX_COMPILER_ID}, libFuzzer needs clang: fuzz target skipped")
  endif()
endif()
