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

# Real-data tests: the per-placement targets on ../shared/data/real (or $WALKCOMPASS_CORPUS).
# Label "real"; each test prints that it was skipped when the corpus is absent.
file(GLOB WALKCOMPASS_REAL_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/real/*_test.cpp)
if(WALKCOMPASS_REAL_TESTS)
  add_executable(walkcompass_real_tests ${WALKCOMPASS_REAL_TESTS})
  target_link_libraries(walkcompass_real_tests PRIVATE walkcompass GTest::gtest_main)
  target_compile_options(walkcompass_real_tests PRIVATE ${WALKCOMPASS_WARNINGS})
  target_compile_definitions(walkcompass_real_tests PRIVATE
    WALKCOMPASS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(walkcompass_real_tests PROPERTIES LABELS real DISCOVERY_TIMEOUT 60)
endif()

# The command-line tool, tested through CTest (cli label).
if(WALKCOMPASS_BUILD_TOOL)
  include(${CMAKE_CURRENT_SOURCE_DIR}/cli_tests.cmake OPTIONAL)
  include(${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_input_tests.cmake)
endif()
