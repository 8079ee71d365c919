# Seed 001 side by side with the paper, with calibrated micro-parameters (README.md beside this file).
add_test(NAME validation.seed001_paper
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run_case.py --build ${PROJECT_BINARY_DIR}
                 --out ${PROJECT_BINARY_DIR}/validation/seed001_paper --mode quick)
set_tests_properties(validation.seed001_paper PROPERTIES LABELS validation TIMEOUT 900)
