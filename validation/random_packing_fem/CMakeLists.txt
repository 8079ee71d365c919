# Random packing elastic stage against rockfem (README.md): needs rockdem and rockfem.
if(ROCKDEM_WITH_FEM)
  add_test(NAME validation.random_packing_fem
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run_case.py
                   --build ${PROJECT_BINARY_DIR} --out ${PROJECT_BINARY_DIR}/validation/random_packing_fem --mode quick)
  set_tests_properties(validation.random_packing_fem PROPERTIES LABELS validation TIMEOUT 900)
endif()
