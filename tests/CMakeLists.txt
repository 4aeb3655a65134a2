find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests live next to the code they test (src/<module>/*_test.cpp); fast, no corpus needed.
file(GLOB_RECURSE WALKCOMPASS_UNIT_TESTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*_test.cpp)
add_executable(walkcompass_unit_tests ${WALKCOMPASS_UNIT_TESTS})
target_link_libraries(walkcompass_unit_tests PRIVATE walkcompass GTest::gtest_main)
target_compile_options(walkcompass_unit_tests PRIVATE ${WALKCOMPASS_WARNINGS})
# Internal headers (src/util/) for the tests of what they declare.
target_include_directories(walkcompass_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(walkcompass_unit_tests PRIVATE
  WALKCOMPASS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(walkcompass_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# Tests on the real corpus, one executable per folder of *_test.cpp files: the per-placement
# targets on ../shared/data/real (or $WALKCOMPASS_CORPUS; tests/real, label "real") and the
# generalisation targets (per walker, held in front, re-mounting, a small population; tests/lowo,
# labels "real" and "lowo"). Each test prints that it was skipped when the corpus is absent.
# (Tests listed from the sources, gtest_add_tests: the discovered kind take one label only.)
function(walkcompass_add_data_tests name)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*_test.cpp)
  if(sources)
    add_executable(walkcompass_${name}_tests ${sources})
    target_link_libraries(walkcompass_${name}_tests PRIVATE walkcompass GTest::gtest_main)
    target_compile_options(walkcompass_${name}_tests PRIVATE ${WALKCOMPASS_WARNINGS})
    target_compile_definitions(walkcompass_${name}_tests PRIVATE
      WALKCOMPASS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    gtest_add_tests(TARGET walkcompass_${name}_tests SOURCES ${sources} TEST_LIST tests)
    set_tests_properties(${tests} PROPERTIES LABELS "${ARGN}")
  endif()
endfunction()
walkcompass_add_data_tests(real real)
walkcompass_add_data_tests(lowo real lowo)

# The command-line tool, tested through CTest (cli label).
if(WALKCOMPASS_BUILD_TOOL)
  include(${CMAKE_CURRENT_SOURCE_DIR}/cli_tests.cmake OPTIONAL)
  include(${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_input_tests.cmake)
endif()

# The installed package from its consumers' side: a pure-C CMake project, a C++ one and a C
# program built with pkg-config, against `cmake --install` into a prefix in the build tree
# (tests/install/consume.cmake). Label "install"; builds whole programs, so not among the fast.
# Not in sanitizer builds: their libraries need the sanitizer runtimes the consumers do not link.
if(NOT WALKCOMPASS_SANITIZE AND NOT WALKCOMPASS_FUZZ)
  add_test(NAME install.consumers COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/install_consumers
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DSAMPLE=${PROJECT_SOURCE_DIR}/data/sample
    -DCC=${CMAKE_C_COMPILER} -P ${CMAKE_CURRENT_SOURCE_DIR}/install/consume.cmake)
  set_tests_properties(install.consumers PROPERTIES LABELS install TIMEOUT 900)
endif()

# Layers: no core source or header includes an io, eval or sim header (tests/layers.cmake).
list(JOIN WALKCOMPASS_CORE_SOURCES "\n" core_sources)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/core_sources.txt "${core_sources}\n")
add_test(NAME layers.core_includes COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
  -DCORE_SOURCES_FILE=${CMAKE_CURRENT_BINARY_DIR}/core_sources.txt
  -P ${CMAKE_CURRENT_SOURCE_DIR}/layers.cmake)
set_tests_properties(layers.core_includes PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "none includes io, eval or sim")

# `walkcompass report` in headless Chromium, the JSON of info and batch (label "report").
add_subdirectory(report)

# Function length: no non-test function over 100 lines (scripts/long_functions.py), and the
# scan itself checked on a fixed source.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME style.long_functions
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/long_functions.py)
  add_test(NAME style.long_functions_self_test
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/long_functions.py --self-test)
  set_tests_properties(style.long_functions PROPERTIES LABELS unit
    PASS_REGULAR_EXPRESSION "none over 100 lines")
  set_tests_properties(style.long_functions_self_test PROPERTIES LABELS unit
    PASS_REGULAR_EXPRESSION "self-test passed")
endif()
