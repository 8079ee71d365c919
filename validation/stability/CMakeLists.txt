# Stability on stiff and extreme cases (README.md beside this file).
add_test(NAME validation.stability
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run_case.py --build ${PROJECT_BINARY_DIR}
                 --out ${PROJECT_BINARY_DIR}/validation/stability --mode quick)
set_tests_properties(validation.stability PROPERTIES LABELS validation TIMEOUT 600)
