cmake_minimum_required(VERSION 3.25)
project(walkcompass VERSION 0.1.0 LANGUAGES CXX C
        DESCRIPTION "Walking direction from a phone's sensors, held any way (WalkCompass, MobiSys 2014)")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(WALKCOMPASS_WERROR "Treat warnings as errors" OFF)
option(WALKCOMPASS_BUILD_TESTS "Build the tests" ON)
option(WALKCOMPASS_BUILD_TOOL "Build the walkcompass command" ON)
option(WALKCOMPASS_BUILD_BENCH "Build the benchmarks (Google Benchmark)" ON)

option(WALKCOMPASS_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(WALKCOMPASS_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; implies the sanitizers)" OFF)

# ---- sanitizers and fuzzing (docs/fuzzing.md) ------------------------------------------------
# Set before any target so that the library, the tool, the tests and the fuzz targets all get
# them. -fno-sanitize-recover=all: the first UBSan report aborts (a failing test, not a log line).
if(WALKCOMPASS_SANITIZE OR WALKCOMPASS_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
if(WALKCOMPASS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "WALKCOMPASS_FUZZ needs clang (libFuzzer): configure with "
                        "-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
  # Coverage instrumentation everywhere; the fuzz targets link libFuzzer's main (fuzz/).
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

include(GNUInstallDirs)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

set(WALKCOMPASS_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(WALKCOMPASS_WERROR)
  list(APPEND WALKCOMPASS_WARNINGS -Werror)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    # GCC 12 reports false -Wrestrict in libstdc++'s std::string at -O3 (GCC bug 105329).
    list(APPEND WALKCOMPASS_WARNINGS -Wno-restrict)
  endif()
endif()

# ---- library -------------------------------------------------------------------------------
# Every module folder under src/ (io, attitude, gait, local, sim, eval, core) contributes its
# .cpp files; *_test.cpp files beside them are the unit tests.
file(GLOB_RECURSE WALKCOMPASS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER WALKCOMPASS_SOURCES EXCLUDE REGEX "_test\\.cpp$")
add_library(walkcompass ${WALKCOMPASS_SOURCES})
add_library(walkcompass::walkcompass ALIAS walkcompass)
target_include_directories(walkcompass PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Internal headers shared across modules (src/util/), never installed.
target_include_directories(walkcompass PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(walkcompass PUBLIC Eigen3::Eigen)
target_compile_features(walkcompass PUBLIC cxx_std_20)
target_compile_options(walkcompass PRIVATE ${WALKCOMPASS_WARNINGS})
set_target_properties(walkcompass PROPERTIES POSITION_INDEPENDENT_CODE ON)

# meta.json is parsed with nlohmann/json (header-only, private to the library).
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(walkcompass PRIVATE nlohmann_json::nlohmann_json)
# Zipped exports (phyphox, Sensor Logger) are read with libzip (Debian libzip-dev) when present;
# without it a zip is refused with "unzip first" (src/io/zip_export.cpp).
# (Found by file: Debian's libzip CMake package names tools of another package.)
find_path(WALKCOMPASS_LIBZIP_INCLUDE zip.h)
find_library(WALKCOMPASS_LIBZIP_LIBRARY zip)
if(WALKCOMPASS_LIBZIP_INCLUDE AND WALKCOMPASS_LIBZIP_LIBRARY)
  target_link_libraries(walkcompass PRIVATE ${WALKCOMPASS_LIBZIP_LIBRARY})
  set_source_files_properties(src/io/zip_export.cpp PROPERTIES COMPILE_DEFINITIONS
    WALKCOMPASS_HAVE_LIBZIP=1)
endif()

# ---- command-line tool -----------------------------------------------------------------------
if(WALKCOMPASS_BUILD_TOOL)
  find_package(CLI11 REQUIRED)
  find_package(Threads REQUIRED)  # batch and eval --jobs
  file(GLOB WALKCOMPASS_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/walkcompass/*.cpp)
  add_executable(walkcompass_cli ${WALKCOMPASS_TOOL_SOURCES})
  set_target_properties(walkcompass_cli PROPERTIES OUTPUT_NAME walkcompass)
  target_link_libraries(walkcompass_cli PRIVATE walkcompass CLI11::CLI11 nlohmann_json::nlohmann_json
    Threads::Threads)
  target_compile_options(walkcompass_cli PRIVATE ${WALKCOMPASS_WARNINGS})
  install(TARGETS walkcompass_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# ---- install / package -----------------------------------------------------------------------
include(CMakePackageConfigHelpers)
install(TARGETS walkcompass EXPORT walkcompassTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/walkcompass DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT walkcompassTargets NAMESPACE walkcompass:: FILE walkcompassTargets.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/walkcompass)
configure_package_config_file(cmake/walkcompassConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/walkcompassConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/walkcompass)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/walkcompassConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/walkcompassConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/walkcompassConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/walkcompass)

# ---- tests ----------------------------------------------------------------------------------
if(WALKCOMPASS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/c_api/CMakeLists.txt)
    add_subdirectory(tests/c_api)
  endif()
endif()

# ---- fuzz targets ---------------------------------------------------------------------------
if(WALKCOMPASS_FUZZ)
  add_subdirectory(fuzz)
endif()

# ---- benchmarks -----------------------------------------------------------------------------
if(WALKCOMPASS_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
