find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per model/unit (style.md: one test file per model).
set(BLASTSPH_UNIT_TESTS
  test_kernel
  test_neighbors
  test_load_balance
  test_jwl
  test_exact_riemann
  test_exact_detonation
  test_vtu
  test_case_reader
  test_drucker_prager
  test_grady_kipp
  test_stress_split
  test_artificial_stress
  test_fragments
  test_size_distribution
  test_checkpoint
  test_unreacted
  test_density_cutoff
  test_viscosity_switch
  test_plastic_flow
  test_jaumann
  test_solid_eos
  test_directory_lock
  test_interface_stress
  test_decked_lighting
)
foreach(t ${BLASTSPH_UNIT_TESTS})
  add_executable(${t} unit/${t}.cpp)
  target_link_libraries(${t} PRIVATE blastsph_core GTest::gtest_main)
  gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endforeach()

# The command line's "did you mean" (a header of app/, not of the core library).
add_executable(test_option_suggestion unit/test_option_suggestion.cpp)
target_include_directories(test_option_suggestion PRIVATE ${PROJECT_SOURCE_DIR}/app ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(test_option_suggestion PRIVATE GTest::gtest_main)
gtest_discover_tests(test_option_suggestion DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# Whole cases against exact solutions and the paper's numbers.
set(BLASTSPH_VERIFICATION_TESTS
  verify_sod
  verify_tnt_1d
  verify_bad_input
  verify_threads
  verify_slab_2d
  verify_rock_waves
  verify_rock_shock
  verify_artificial_stress
  verify_rock_strength
  verify_interface
  verify_rock_blast
  verify_restart
  verify_gradient_correction
  verify_continuity
  verify_rock_pair_sums
)
foreach(t ${BLASTSPH_VERIFICATION_TESTS})
  add_executable(${t} verification/${t}.cpp)
  target_link_libraries(${t} PRIVATE blastsph_core GTest::gtest_main)
  target_compile_definitions(${t} PRIVATE BLASTSPH_EXE="$<TARGET_FILE:blastsph>")
  gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS verification TIMEOUT 900)
endforeach()

# The short fuzz run of the case-file and checkpoint readers (issue 6): tools/fuzz.sh builds the
# libFuzzer harnesses with clang-14 + ASan + UBSan in its own build tree (only the 9 core files the
# readers need, about 1 min on 2 cores) and runs each for 30 s; any crash, sanitizer report, leak or
# timeout fails the test.
option(BLASTSPH_FUZZ_IN_TESTS "Run the 30 s libFuzzer runs as part of ctest" ON)
if(BLASTSPH_FUZZ_IN_TESTS)
  add_test(NAME fuzz_readers COMMAND bash ${PROJECT_SOURCE_DIR}/tools/fuzz.sh 30)
  set_tests_properties(fuzz_readers PROPERTIES LABELS fuzz TIMEOUT 1200
    ENVIRONMENT "BLASTSPH_FUZZ_BUILD=${CMAKE_BINARY_DIR}/fuzz")
endif()

# The 1D Lagrangian reference hydrocode of the program burn (tools/lagrange_burn.py, not SPH)
# against the exact weak point of the Rayleigh line; it is the converged reference for the 2D
# slab's centre-line peaks in docs/validation.md. Needs Debian's python3 with numpy.
find_program(BLASTSPH_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(BLASTSPH_DEBIAN_PYTHON)
  add_test(NAME lagrange_burn_reference
           COMMAND ${BLASTSPH_DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/tools/test_lagrange_burn.py)
  set_tests_properties(lagrange_burn_reference PROPERTIES LABELS verification TIMEOUT 300)
  # make bench's --record: the row goes into docs/benchmarks.md's log table, nothing else changes
  add_test(NAME bench_record COMMAND ${BLASTSPH_DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/tools/test_bench_record.py)
  set_tests_properties(bench_record PROPERTIES LABELS unit TIMEOUT 60)
  # tools/interface_rule_study.py, whose numbers docs/validation.md quotes: its elastic box with
  # both interface stress rules, and its damage-zone readout (needs python3-meshio)
  add_test(NAME interface_rule_study
           COMMAND ${BLASTSPH_DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/tools/test_interface_rule_study.py $<TARGET_FILE:blastsph>)
  set_tests_properties(interface_rule_study PROPERTIES LABELS verification TIMEOUT 300)
endif()

# Distributed runs (docs/design.md "Several machines"): `mpiexec -np 2|3 blastsph run` writes the
# same files, byte for byte, as one process (tests/mpi/verify_mpi.sh). Only with MPI found.
if(TARGET blastsph_mpi AND BLASTSPH_MPIEXEC)
  add_test(NAME verify_mpi COMMAND bash ${PROJECT_SOURCE_DIR}/tests/mpi/verify_mpi.sh $<TARGET_FILE:blastsph>
           ${BLASTSPH_MPIEXEC} ${PROJECT_SOURCE_DIR})
  # RUN_SERIAL: its processes want the cores to themselves
  set_tests_properties(verify_mpi PROPERTIES LABELS verification TIMEOUT 600 RUN_SERIAL TRUE)
endif()
