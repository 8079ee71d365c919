# Strength sampling against GSL: a small driver linked to rockdem_core reads the bond strengths of generated
# specimens and applies the statistics of dem/specimen/sample_statistics.h (README.md beside this file).
add_executable(validation_strength_check strength_check.cpp)
target_link_libraries(validation_strength_check PRIVATE rockdem_core CLI11::CLI11)
rockdem_target_defaults(validation_strength_check)
set_target_properties(validation_strength_check PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

add_test(NAME validation.strength_sampling
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run_case.py --build ${PROJECT_BINARY_DIR}
                 --out ${PROJECT_BINARY_DIR}/validation/strength_sampling --mode quick)
set_tests_properties(validation.strength_sampling PROPERTIES LABELS validation TIMEOUT 300)
