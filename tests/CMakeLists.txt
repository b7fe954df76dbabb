# The test suite: one cmocka program per library module, and CLI tests that
# run the real `rootless` binary. Every test here must be able to fail.
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)

# rr_add_test(NAME SOURCES...): a cmocka program linked to the library, which
# may also see the library's private headers in src/.
function(rr_add_test name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${ROOTLESS_WARNINGS})
  target_link_libraries(${name} PRIVATE rootless PkgConfig::CMOCKA m)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "ROOTLESS_SOURCE_DIR=${PROJECT_SOURCE_DIR};ROOTLESS_BIN=$<TARGET_FILE:rootless_cli>")
endfunction()

rr_add_test(test_dynamics test_dynamics.c)
rr_add_test(test_gait test_gait.c)
rr_add_test(test_problem test_problem.c)
rr_add_test(test_sim test_sim.c)
rr_add_test(test_decompose test_decompose.c)
rr_add_test(test_nlopt test_nlopt.c)
rr_add_test(test_plan test_plan.c)
rr_add_test(test_plan_guess test_plan_guess.c)
rr_add_test(test_plan_descent test_plan_descent.c)
rr_add_test(test_replay test_replay.c)
rr_add_test(test_run test_run.c)
rr_add_test(test_library test_library.c)
rr_add_test(test_embed test_embed.c)
target_link_libraries(test_library PRIVATE PkgConfig::SQLITE3) # to damage databases on purpose

# CLI tests: shell scripts that run the built binary
function(rr_add_cli_test name)
  add_test(NAME ${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/${name}.sh)
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "ROOTLESS_SOURCE_DIR=${PROJECT_SOURCE_DIR};ROOTLESS_BIN=$<TARGET_FILE:rootless_cli>")
endfunction()
rr_add_cli_test(test_simulate_cli)
rr_add_cli_test(test_bench_cli)
rr_add_cli_test(test_bad_input_cli)
rr_add_cli_test(test_hostile_loader)
rr_add_cli_test(test_library_cli)
rr_add_cli_test(test_plan_cli)
rr_add_cli_test(test_far_problems)
rr_add_cli_test(test_plan_library_map)
rr_add_cli_test(test_pool_cli)
rr_add_cli_test(test_gallery_files)
# hostile files: outputs that are inputs, modes, signals, tampered libraries
add_executable(sql_exec tools/sql_exec.c)
target_compile_options(sql_exec PRIVATE ${ROOTLESS_WARNINGS})
target_link_libraries(sql_exec PRIVATE PkgConfig::SQLITE3)
rr_add_cli_test(test_hostile_files)
set_property(TEST test_hostile_files APPEND PROPERTY ENVIRONMENT "ROOTLESS_SQL_EXEC=$<TARGET_FILE:sql_exec>")
# an installed librootless used by another project (not with sanitizers: the
# consumer would need their runtime too)
if(NOT ROOTLESS_SANITIZE AND NOT ROOTLESS_FUZZ)
  rr_add_cli_test(test_install)
endif()

# Figures and animations: plot needs gnuplot, animate's browser check needs
# chromium and png_probe (libpng); each test is skipped (exit 77) without them.
pkg_check_modules(PNG QUIET IMPORTED_TARGET libpng)
if(PNG_FOUND)
  add_executable(png_probe tools/png_probe.c)
  target_compile_options(png_probe PRIVATE ${ROOTLESS_WARNINGS})
  target_link_libraries(png_probe PRIVATE PkgConfig::PNG)
  set(RR_PNG_PROBE "ROOTLESS_PNG_PROBE=$<TARGET_FILE:png_probe>")
else()
  message(STATUS "libpng not found: the animation test will skip its browser check")
  set(RR_PNG_PROBE "ROOTLESS_PNG_PROBE=")
endif()
foreach(t test_plot_cli test_animate_cli test_hostile_plot)
  rr_add_cli_test(${t})
  set_property(TEST ${t} APPEND PROPERTY ENVIRONMENT ${RR_PNG_PROBE}
    "ROOTLESS_TEST_OUTPUT=${CMAKE_CURRENT_BINARY_DIR}/output/${t}")
  set_tests_properties(${t} PROPERTIES SKIP_RETURN_CODE 77)
endforeach()
# the hostile-input property test runs gnuplot some 120 times (about 1 min,
# 3 on a loaded machine): bounded
set_tests_properties(test_hostile_plot PROPERTIES TIMEOUT 600)

# Fuzz regressions: the fuzz targets' entry points (tests/fuzz/fuzz_*.c) run
# by a plain driver on every input that ever crashed them
# (tests/fuzz/regressions/<target>/) and on their seeds, in every build; in
# the sanitizer build this is where a fixed bug would show again.
foreach(t problem result library)
  add_executable(replay_${t} fuzz/fuzz_${t}.c fuzz/fuzz_replay.c)
  target_compile_options(replay_${t} PRIVATE ${ROOTLESS_WARNINGS})
  target_link_libraries(replay_${t} PRIVATE rootless)
endforeach()
add_test(NAME fuzz_regressions_problem COMMAND replay_problem
  ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions/problem ${PROJECT_SOURCE_DIR}/problems
  ${CMAKE_CURRENT_SOURCE_DIR}/data/problems)
add_test(NAME fuzz_regressions_result COMMAND replay_result
  ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions/result ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/seeds/result)
add_test(NAME fuzz_regressions_library COMMAND replay_library
  ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions/library ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/seeds/library)
# an input that once made the loader loop forever must fail the test, not hang it
set_tests_properties(fuzz_regressions_problem fuzz_regressions_result fuzz_regressions_library
  PROPERTIES TIMEOUT 120)
