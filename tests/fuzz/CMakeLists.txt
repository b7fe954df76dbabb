# libFuzzer targets (ROOTLESS_FUZZ=ON, clang): each links one
# LLVMFuzzerTestOneInput with libFuzzer's driver; the whole build is under
# ASan and UBSan (see the top-level CMakeLists.txt). scripts/fuzz.sh runs
# them on the seed corpora for a bounded time. The same sources are replayed
# on tests/fuzz/regressions/ by ctest in every build (tests/CMakeLists.txt).
foreach(t fuzz_problem fuzz_result fuzz_library)
  add_executable(${t} ${t}.c)
  target_compile_options(${t} PRIVATE ${ROOTLESS_WARNINGS})
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${t} PRIVATE rootless)
endforeach()
