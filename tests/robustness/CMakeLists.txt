# Robustness (issue 8): bad input through the real commands, interrupted runs (kill -9, resume),
# reproducibility, and the scene-parser fuzzer (optional, tests/fuzz).
find_program(ROCKDEM_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_test(NAME robustness.bad_scenes_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_scenes_cli.sh $<TARGET_FILE:rockdem> ${PROJECT_SOURCE_DIR})
set_tests_properties(robustness.bad_scenes_cli PROPERTIES LABELS unit TIMEOUT 120)
foreach(case reproducible readable_after_kill resume)
  add_test(NAME robustness.${case}
           COMMAND ${ROCKDEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/run_robustness.py $<TARGET_FILE:rockdem>
                   ${PROJECT_SOURCE_DIR} ${case})
  set_tests_properties(robustness.${case} PROPERTIES LABELS regression TIMEOUT 300)
endforeach()
add_subdirectory(${PROJECT_SOURCE_DIR}/tests/fuzz ${CMAKE_CURRENT_BINARY_DIR}/fuzz)
