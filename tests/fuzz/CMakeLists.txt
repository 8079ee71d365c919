# The scene-parser fuzzer (optional: ROCKDEM_FUZZ=ON with clang, see cmake/RockdemWarnings.cmake). The
# CTest case robustness.fuzz_scene runs it for 20 s on a corpus seeded from scenes/ and tests/bad_scenes/
# and fails on any crash, timeout or sanitizer report; without the fuzz build it is reported as skipped.
if(ROCKDEM_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_executable(rockdem_fuzz_scene fuzz_scene.cpp)
  target_link_libraries(rockdem_fuzz_scene PRIVATE rockdem_core)
  rockdem_target_defaults(rockdem_fuzz_scene)
  target_link_options(rockdem_fuzz_scene PRIVATE -fsanitize=fuzzer)
  add_test(NAME robustness.fuzz_scene
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh $<TARGET_FILE:rockdem_fuzz_scene> ${PROJECT_SOURCE_DIR} 20)
else()
  add_test(NAME robustness.fuzz_scene COMMAND ${CMAKE_COMMAND} -E echo
           "scene fuzzer not built (configure with clang and -DROCKDEM_FUZZ=ON): skipped")
  set_tests_properties(robustness.fuzz_scene PROPERTIES SKIP_REGULAR_EXPRESSION "skipped")
endif()
set_tests_properties(robustness.fuzz_scene PROPERTIES LABELS unit TIMEOUT 120)
