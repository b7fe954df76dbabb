# The speed benchmark of issue 2 (not a test: it prints numbers and is not
# registered with ctest). MuJoCo is timed beside rootless when Debian's
# libmujoco-dev is found and ROOTLESS_MUJOCO is ON; otherwise the MuJoCo
# columns are left out and the program says so.
add_executable(bench_dynamics
  bench_main.c
  bench_util.c
  bench_rootless.c
  bench_mujoco.c
)
target_include_directories(bench_dynamics PRIVATE ${PROJECT_SOURCE_DIR}/src
  ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(bench_dynamics PRIVATE ${ROOTLESS_WARNINGS})
# clock_gettime is POSIX; the library itself stays plain C11
target_compile_definitions(bench_dynamics PRIVATE _POSIX_C_SOURCE=200809L
  ROOTLESS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bench_dynamics PRIVATE rootless m)

set(ROOTLESS_HAVE_MUJOCO OFF)
if(ROOTLESS_MUJOCO)
  find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
  find_library(MUJOCO_LIBRARY mujoco)
  if(MUJOCO_INCLUDE_DIR AND MUJOCO_LIBRARY)
    set(ROOTLESS_HAVE_MUJOCO ON)
    # MuJoCo's headers use extensions: keep our warnings off them
    target_include_directories(bench_dynamics SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
    target_compile_definitions(bench_dynamics PRIVATE BENCH_HAVE_MUJOCO=1)
    target_link_libraries(bench_dynamics PRIVATE ${MUJOCO_LIBRARY})
  endif()
endif()
message(STATUS "rootless benchmarks: MuJoCo ${ROOTLESS_HAVE_MUJOCO}")

# The planner's speed on the shipped problems (issue 3): sensitivities
# against finite differences, and single against multiple shooting.
add_executable(bench_plan bench_plan.c)
target_compile_options(bench_plan PRIVATE ${ROOTLESS_WARNINGS})
target_compile_definitions(bench_plan PRIVATE ROOTLESS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bench_plan PRIVATE rootless m)

# Where a sensitivity run's work goes (issue 14.2): CVODES' counters of one
# plain and one sensitivity run of single shooting at a problem's gait.
add_executable(bench_sens bench_sens.c bench_util.c)
target_include_directories(bench_sens PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_options(bench_sens PRIVATE ${ROOTLESS_WARNINGS})
target_compile_definitions(bench_sens PRIVATE _POSIX_C_SOURCE=200809L)
target_link_libraries(bench_sens PRIVATE rootless SUNDIALS::cvodes_shared m)
