cmake_minimum_required(VERSION 3.20)
# the version's one source is include/rootless/version.h (rr_version())
file(STRINGS include/rootless/version.h _rr_version_lines
  REGEX "^#define ROOTLESS_VERSION_(MAJOR|MINOR|PATCH) ")
foreach(_rr_line IN LISTS _rr_version_lines)
  string(REGEX MATCH "ROOTLESS_VERSION_([A-Z]+) ([0-9]+)" _ "${_rr_line}")
  set(_rr_version_${CMAKE_MATCH_1} ${CMAKE_MATCH_2})
endforeach()
project(rootless
  VERSION ${_rr_version_MAJOR}.${_rr_version_MINOR}.${_rr_version_PATCH}
  LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ROOTLESS_WERROR "Treat warnings as errors" OFF)
option(ROOTLESS_TESTS "Build the test suite" ON)
option(ROOTLESS_BENCHMARKS "Build the benchmark programs" ON)
option(ROOTLESS_MUJOCO "Time MuJoCo beside rootless in the benchmarks (libmujoco-dev)" ON)
set(ROOTLESS_MPI AUTO CACHE STRING
  "MPI for `mpirun ... rootless library build`: AUTO (when found), ON (required) or OFF")
set_property(CACHE ROOTLESS_MPI PROPERTY STRINGS AUTO ON OFF)
set(ROOTLESS_PYTHON AUTO CACHE STRING
  "The Python package (python/): AUTO (when python3 has cffi and numpy), ON (required) or OFF")
set_property(CACHE ROOTLESS_PYTHON PROPERTY STRINGS AUTO ON OFF)
option(ROOTLESS_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ROOTLESS_FUZZ "Build the libFuzzer targets in tests/fuzz (needs clang)" OFF)

# Sanitizers apply to every target (library, CLI, tests, fuzzers); UBSan
# findings abort instead of printing and going on, so a test can fail on one.
if(ROOTLESS_SANITIZE OR ROOTLESS_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
    -fno-omit-frame-pointer -g -O1) # -O1: quicker to build, still fast enough to test
  add_link_options(-fsanitize=address,undefined)
endif()
if(ROOTLESS_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ROOTLESS_FUZZ needs clang (libFuzzer): configure with CC=clang")
  endif()
  # coverage feedback for libFuzzer in everything; tests/fuzz links the driver
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

include(GNUInstallDirs)
find_package(PkgConfig REQUIRED)
find_package(SUNDIALS 6 REQUIRED COMPONENTS cvodes nvecserial sunmatrixdense sunlinsoldense)
pkg_check_modules(FYAML REQUIRED IMPORTED_TARGET libfyaml)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
find_package(OpenMP REQUIRED COMPONENTS C)
find_package(Threads REQUIRED) # the worker pool (pool.c)

set(ROOTLESS_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wmissing-prototypes
    -Wstrict-prototypes -Wpointer-arith -Wcast-qual -Wundef)
if(ROOTLESS_WERROR)
  list(APPEND ROOTLESS_WARNINGS -Werror)
endif()

# ---- the library ------------------------------------------------------------
add_library(rootless
  src/version.c
  src/status.c
  src/model.c
  src/gait.c
  src/linalg.c
  src/kinematics.c
  src/inertia.c
  src/friction.c
  src/drive.c
  src/dynamics.c
  src/tangent.c
  src/decompose.c
  src/observe.c
  src/initial.c
  src/sim_options.c
  src/sim_cvodes.c
  src/sim_tangent.c
  src/linsol_structured.c
  src/sundials_fast.c
  src/read_bounded.c
  src/problem_schema.c
  src/problem_grid.c
  src/problem_doc.c
  src/problem_override.c
  src/problem_read.c
  src/problem_write.c
  src/problem_plan.c
  src/trajectory_csv.c
  src/run.c
  src/shooting.c
  src/shooting_lift.c
  src/shooting_abs.c
  src/shooting_condense.c
  src/solve_ipopt.c
  src/solve_nlopt.c
  src/gait_map.c
  src/plan.c
  src/plan_common.c
  src/plan_guess.c
  src/plan_history.c
  src/plan_ipopt.c
  src/plan_newton.c
  src/plan_descent.c
  src/plan_homotopy.c
  src/plan_starts.c
  src/replay.c
  src/pool.c
  src/result_json.c
  src/library_grid.c
  src/library_interp.c
  src/library_eval.c
  src/library_db.c
  src/library_rows.c
  src/library_query.c
)
add_library(rootless::rootless ALIAS rootless)
target_include_directories(rootless
  PUBLIC  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(rootless PRIVATE ${ROOTLESS_WARNINGS})
target_compile_definitions(rootless PRIVATE ROOTLESS_VERSION="${PROJECT_VERSION}")
target_link_libraries(rootless
  PUBLIC  SUNDIALS::cvodes_shared
  PRIVATE SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared
          SUNDIALS::sunlinsoldense_shared PkgConfig::FYAML PkgConfig::IPOPT PkgConfig::CJSON
          PkgConfig::SQLITE3
          PkgConfig::NLOPT
          OpenMP::OpenMP_C Threads::Threads m)
set_target_properties(rootless PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0)

# ---- the command-line program -------------------------------------------------
add_executable(rootless_cli
  src/cli/main.c
  src/cli/args.c
  src/cli/atomic_file.c
  src/cli/interrupt.c
  src/cli/outputs.c
  src/cli/progress.c
  src/cli/run.c
  src/cli/cmd_simulate.c
  src/cli/cmd_analyze.c
  src/cli/cmd_plan.c
  src/cli/cmd_bench.c
  src/cli/bench_spawn.c
  src/cli/bench_rundir.c
  src/cli/bench_worker.c
  src/cli/bench_report.c
  src/cli/trajectory_read.c
  src/cli/body_geometry.c
  src/cli/figure_opts.c
  src/cli/gnuplot.c
  src/cli/gnuplot_text.c
  src/cli/cmd_plot.c
  src/cli/plot_script.c
  src/cli/plot_time.c
  src/cli/plot_path.c
  src/cli/plot_result.c
  src/cli/plot_profile.c
  src/cli/plot_library.c
  src/cli/animate_html.c
  src/cli/cmd_animate.c
  src/cli/cmd_library.c
  src/cli/library_build.c
  src/cli/library_lock.c
  src/cli/library_mpi.c
)
set_target_properties(rootless_cli PROPERTIES OUTPUT_NAME rootless)
target_include_directories(rootless_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(rootless_cli PRIVATE ${ROOTLESS_WARNINGS})
# the CLI uses POSIX (signals, mkstemp, fsync, getopt_long); the library is plain C11
target_compile_definitions(rootless_cli PRIVATE ROOTLESS_VERSION="${PROJECT_VERSION}"
  _POSIX_C_SOURCE=200809L)
target_link_libraries(rootless_cli PRIVATE rootless PkgConfig::FYAML m)
# library build: worker threads, and MPI ranks when MPI is there (library_mpi.c)
target_link_libraries(rootless_cli PRIVATE Threads::Threads)
if(ROOTLESS_MPI STREQUAL "ON")
  find_package(MPI REQUIRED COMPONENTS C)
elseif(ROOTLESS_MPI STREQUAL "AUTO")
  find_package(MPI QUIET COMPONENTS C)
endif()
if(MPI_C_FOUND AND NOT ROOTLESS_MPI STREQUAL "OFF")
  target_compile_definitions(rootless_cli PRIVATE ROOTLESS_HAVE_MPI=1)
  target_link_libraries(rootless_cli PRIVATE MPI::MPI_C)
  message(STATUS "rootless library build: MPI ${MPI_C_VERSION} (mpirun: ${MPIEXEC_EXECUTABLE})")
else()
  message(STATUS "rootless library build: without MPI")
endif()

# ---- install ------------------------------------------------------------------
install(TARGETS rootless rootless_cli EXPORT rootlessTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/rootless DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT rootlessTargets NAMESPACE rootless::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rootless)
configure_file(cmake/rootlessConfig.cmake.in rootlessConfig.cmake @ONLY)
# find_package(rootless 0.1): a release is compatible with the requests of
# its own major version (0.x: of its own minor version, as 0.x promises less)
include(CMakePackageConfigHelpers)
write_basic_package_version_file(rootlessConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/rootlessConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/rootlessConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rootless)
# the .pc finds its prefix from where it lies (pkg-config's pcfiledir), so
# `cmake --install --prefix DIR` anywhere gives a working file
file(RELATIVE_PATH ROOTLESS_PC_TO_PREFIX "/p/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/p")
configure_file(cmake/rootless.pc.in rootless.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/rootless.pc
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# the documents --help points at, the example problems, and rootless(1),
# made from the program's own --help by help2man (scripts/make-manpage.sh)
install(FILES README.md LICENSE CITATION.cff DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs)
install(DIRECTORY problems/ DESTINATION ${CMAKE_INSTALL_DATADIR}/rootless/problems)
find_program(HELP2MAN help2man)
if(HELP2MAN)
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/rootless.1
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/make-manpage.sh
            $<TARGET_FILE:rootless_cli> ${CMAKE_CURRENT_BINARY_DIR}/rootless.1
    DEPENDS rootless_cli ${CMAKE_CURRENT_SOURCE_DIR}/scripts/make-manpage.sh
    COMMENT "rootless.1 from rootless --help (help2man)" VERBATIM)
  add_custom_target(rootless_man ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/rootless.1)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/rootless.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
  message(STATUS "rootless.1: help2man not found, no man page (scripts/install-deps.sh installs it)")
endif()

# ---- tests and benchmarks -------------------------------------------------------
if(ROOTLESS_TESTS)
  enable_testing()
  add_subdirectory(tests)
  # the front page's C example, built and checked against `rootless simulate`
  add_executable(example_simulate examples/simulate.c)
  target_compile_options(example_simulate PRIVATE ${ROOTLESS_WARNINGS})
  target_link_libraries(example_simulate PRIVATE rootless)
  add_test(NAME example_simulate
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli/test_example.sh
            $<TARGET_FILE:example_simulate> $<TARGET_FILE:rootless_cli>
            ${CMAKE_CURRENT_SOURCE_DIR})
endif()
# ---- the Python package (python/CMakeLists.txt) ---------------------------------
# not with sanitizers: python3 would need their runtime preloaded
if(NOT ROOTLESS_PYTHON STREQUAL "OFF" AND NOT ROOTLESS_SANITIZE AND NOT ROOTLESS_FUZZ)
  add_subdirectory(python)
endif()

if(ROOTLESS_BENCHMARKS)
  add_subdirectory(tests/bench)
endif()
if(ROOTLESS_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
