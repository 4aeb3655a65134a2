# libFuzzer targets (WALKCOMPASS_FUZZ=ON, clang): one per reader, meta.json, the .COF reader and the
# streaming core. Run them with scripts/fuzz.sh (docs/fuzzing.md). Every fuzz_TARGET.cpp here is a
# target (scripts/fuzz.sh finds them the same way).
file(GLOB WALKCOMPASS_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
set(WALKCOMPASS_FUZZ_TARGETS)
foreach(src IN LISTS WALKCOMPASS_FUZZ_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  string(REGEX REPLACE "^fuzz_" "" name ${name})
  list(APPEND WALKCOMPASS_FUZZ_TARGETS ${name})
endforeach()
foreach(t IN LISTS WALKCOMPASS_FUZZ_TARGETS)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE walkcompass)
  # internal headers (src/capi/settings.hpp: the C API's settings mapping, fuzz_estimator)
  target_include_directories(fuzz_${t} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(fuzz_${t} PRIVATE ${WALKCOMPASS_WARNINGS})
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
endforeach()
