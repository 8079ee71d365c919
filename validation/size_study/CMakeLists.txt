# Particle-size study of seed 001, an ensemble that also runs under mpirun (README.md beside this file).
add_test(NAME validation.size_study
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run_case.py --build ${PROJECT_BINARY_DIR}
                 --out ${PROJECT_BINARY_DIR}/validation/size_study --mode quick)
set_tests_properties(validation.size_study PROPERTIES LABELS validation TIMEOUT 900)
