# FEM reference tests (tests/CMakeLists.txt adds this folder when ROCKDEM_WITH_FEM is on).
# Labels: unit (fast; most of each case's time is loading deal.II's shared libraries), regression (the
# two-rank comparison, a few seconds with mpirun's start-up), validation (the convergence study on the
# seed-001 prism, about half a minute).

set(ROCKFEM_SCENES ${PROJECT_SOURCE_DIR}/fem_reference/examples)
set(ROCKFEM_TEST_SCENES ${CMAKE_CURRENT_SOURCE_DIR}/scenes)

function(rockfem_test_executable name)
  add_executable(${name} ${ARGN} gtest_mpi_main.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE rockfem_lib GTest::gtest)
  rockdem_target_defaults(${name})
endfunction()

# Serial physics and input tests.
# One CTest case for the whole binary: each process start loads deal.II, Trilinos and PETSc (about 1.5 s
# here), which per-test discovery would pay 16 times. The log lists every GoogleTest case.
rockfem_test_executable(rockfem_unit_tests test_fem_scene.cpp test_fem_prism.cpp test_fem_formulas.cpp)
add_test(NAME fem.unit COMMAND rockfem_unit_tests)
set_tests_properties(fem.unit PROPERTIES LABELS unit TIMEOUT 120)

# 1 and 2 ranks agree: the test binary itself compares MPI_COMM_WORLD with MPI_COMM_SELF.
rockfem_test_executable(rockfem_mpi_tests test_fem_mpi.cpp)
add_test(NAME fem.mpi.two_ranks COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_mpi.sh 2 $<TARGET_FILE:rockfem_mpi_tests>)
set_tests_properties(fem.mpi.two_ranks PROPERTIES LABELS regression SKIP_RETURN_CODE 77 TIMEOUT 120)

# Long: the convergence study of the seed-001 prism with bonded platens.
rockfem_test_executable(rockfem_validation_tests test_fem_validation.cpp)
gtest_discover_tests(rockfem_validation_tests TEST_PREFIX "fem." PROPERTIES LABELS validation DISCOVERY_TIMEOUT 60)

# The command line: bad input exits with status 2 and names file, line, key, given and expected.
set(EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.sh)
set(NO_OUT ${CMAKE_CURRENT_BINARY_DIR}/cli_must_not_exist)
function(rockfem_cli_test name code regex)
  add_test(NAME fem.cli.${name} COMMAND ${EXPECT} ${code} ${regex} $<TARGET_FILE:rockfem> ${ARGN})
  set_tests_properties(fem.cli.${name} PROPERTIES LABELS unit)
endfunction()
rockfem_cli_test(bad_degree 2 "bad_degree.toml:9: key 'fem.degree': given 3, expected an integer in \\[1, 2\\]"
                 run ${ROCKFEM_TEST_SCENES}/bad_degree.toml --out ${NO_OUT})
rockfem_cli_test(unknown_key 2 "unknown_key.toml:4: unknown key 'fem.platen_condition'.*did you mean 'fem.platen'"
                 run ${ROCKFEM_TEST_SCENES}/unknown_key.toml --out ${NO_OUT})
rockfem_cli_test(not_toml 2 "not_toml.toml:2: not valid TOML" run ${ROCKFEM_TEST_SCENES}/not_toml.toml --out ${NO_OUT})
rockfem_cli_test(negative_height 2 "negative_height.toml:2: key 'specimen.height': given -0.2"
                 run ${ROCKFEM_TEST_SCENES}/negative_height.toml --out ${NO_OUT})
rockfem_cli_test(bad_points 2 "points.txt:2: given \"0.0 0.0\", expected three numbers"
                 run ${ROCKFEM_SCENES}/prism_frictionless.toml --points ${ROCKFEM_TEST_SCENES}/points.txt --out ${NO_OUT})
rockfem_cli_test(bad_set 2 "prism_frictionless.toml \\(--set\\): key 'fem.grading': given 9"
                 run ${ROCKFEM_SCENES}/prism_frictionless.toml --set fem.grading=9 --out ${NO_OUT})
rockfem_cli_test(missing_scene 2 "no_such.toml: cannot open the scene file" run no_such.toml --out ${NO_OUT})
rockfem_cli_test(unwritable_output 2 "key 'fem.output_dir': given .*expected a folder that can be created"
                 run ${ROCKFEM_SCENES}/prism_frictionless.toml --out ${ROCKFEM_TEST_SCENES}/points.txt/out)
rockfem_cli_test(unknown_option 2 "--frobnicate" run ${ROCKFEM_SCENES}/prism_frictionless.toml --frobnicate)
rockfem_cli_test(help 0 "fem.convergence_levels" --help)
rockfem_cli_test(schema 0 "fem.youngs_modulus +Pa" schema)
# A bad scene writes nothing.
add_test(NAME fem.cli.bad_input_writes_nothing COMMAND sh -c "test ! -e '${NO_OUT}'")
set_tests_properties(fem.cli.bad_input_writes_nothing PROPERTIES LABELS unit
  DEPENDS "fem.cli.bad_degree;fem.cli.unknown_key;fem.cli.not_toml;fem.cli.negative_height;fem.cli.bad_points;fem.cli.bad_set;fem.cli.missing_scene")
# A good run writes the summary with the documented keys, and a small convergence study its table.
rockfem_cli_test(run_summary 0 "reaction force +4\\.94000000[0-9]e\\+05 N \\(residual\\)"
                 run ${ROCKFEM_SCENES}/prism_frictionless.toml --set fem.refinement=1 --out ${CMAKE_CURRENT_BINARY_DIR}/cli_run)
add_test(NAME fem.cli.summary_keys COMMAND sh -c
  "for k in dofs reaction_force_N reaction_force_traction_N apparent_modulus_Pa lateral_strain wall_s parameters; do grep -q \"\\\"$k\\\":\" '${CMAKE_CURRENT_BINARY_DIR}/cli_run/summary.json' || { echo missing $k; exit 1; }; done")
set_tests_properties(fem.cli.summary_keys PROPERTIES LABELS unit DEPENDS fem.cli.run_summary)
rockfem_cli_test(convergence 0 "against the richardson value"
                 convergence ${ROCKFEM_SCENES}/prism_bonded.toml --set fem.degree=1 --levels 0,1,2
                 --out ${CMAKE_CURRENT_BINARY_DIR}/cli_convergence)
target_compile_definitions(rockfem_validation_tests PRIVATE ROCKFEM_EXAMPLES="${ROCKFEM_SCENES}")
