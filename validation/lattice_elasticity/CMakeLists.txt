# Exact lattice elasticity (README.md): needs rockdem; the rockfem part needs ROCKDEM_WITH_FEM.
add_test(NAME validation.lattice_elasticity
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run_case.py
                 --build ${PROJECT_BINARY_DIR} --out ${PROJECT_BINARY_DIR}/validation/lattice_elasticity --mode quick)
set_tests_properties(validation.lattice_elasticity PROPERTIES LABELS validation TIMEOUT 900)
