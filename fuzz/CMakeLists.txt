# libFuzzer targets (WALKCOMPASS_FUZZ=ON, clang): one per reader, meta.json, the .COF reader and the
# streaming core. Run them with scripts/fuzz.sh (docs/fuzzing.md).
set(WALKCOMPASS_FUZZ_TARGETS trace_dir meta phyphox phyphox_raw sensor_logger ms_ilc ipin
    inria_android inria_ios cof estimator)
foreach(t IN LISTS WALKCOMPASS_FUZZ_TARGETS)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE walkcompass)
  target_compile_options(fuzz_${t} PRIVATE ${WALKCOMPASS_WARNINGS})
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
endforeach()
