# Convergence and cost (README.md): time step, platen speed (rockdem), FEM mesh (rockfem; without it the case
# records the missing binary as a failure).
add_test(NAME validation.convergence
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run_case.py
                 --build ${PROJECT_BINARY_DIR} --out ${PROJECT_BINARY_DIR}/validation/convergence --mode quick)
set_tests_properties(validation.convergence PROPERTIES LABELS validation TIMEOUT 900)
