# The installed package from its consumers' side (ctest: install.*): installs the build into
# PREFIX (checking that the licence and the data notices are there), then configures, builds
# and runs a pure-C CMake consumer, a C++ CMake consumer and a C program built with pkg-config,
# each on the bundled sample; every one must print headings.
#
#   cmake -DBUILD_DIR=... -DWORK=... -DSOURCE_DIR=... -DSAMPLE=... -DCC=... -P consume.cmake
cmake_minimum_required(VERSION 3.25)
set(prefix ${WORK}/prefix)
file(REMOVE_RECURSE ${WORK})

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

# A heading per step, at least ten (examples/CMakeLists.txt checks the same format).
function(check_headings what output)
  if(NOT output MATCHES "^t_s,heading_deg\n([0-9]+\\.[0-9]+,[0-9]+\\.[0-9]\n)(([0-9]+\\.[0-9]+,[0-9]+\\.[0-9]\n)+)")
    message(FATAL_ERROR "${what}: no headings:\n${output}")
  endif()
  string(REGEX MATCHALL "\n[0-9]" lines "${output}")
  list(LENGTH lines n)
  if(n LESS 10)
    message(FATAL_ERROR "${what}: ${n} headings only")
  endif()
  message(STATUS "${what}: ${n} headings")
endfunction()

run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
# The licence of the code and the notices of the bundled data travel with the package.
foreach(f LICENSE data/NOTICE.md data/LICENCE-inria-attitude-CeCILL-2.1 data/geomag/NOTICE.md
          data/formats/NOTICE.md data/formats/ms-ilc/LICENSE)
  if(NOT EXISTS ${prefix}/share/doc/walkcompass/${f})
    message(FATAL_ERROR "not installed: share/doc/walkcompass/${f}")
  endif()
endforeach()

foreach(lang c cpp)
  if(lang STREQUAL "c")
    set(example ${SOURCE_DIR}/examples/heading_per_step.c)
    set(args ${SAMPLE} 45.218 5.807 0.2 2026.5)
  else()
    set(example ${SOURCE_DIR}/examples/heading_per_step.cpp)
    set(args ${SAMPLE})
  endif()
  run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/install/${lang} -B ${WORK}/${lang}
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release -DEXAMPLE_SOURCE=${example})
  run(${CMAKE_COMMAND} --build ${WORK}/${lang})
  run(${WORK}/${lang}/heading_${lang} ${args})
  check_headings("CMake ${lang} consumer" "${run_output}")
endforeach()

# pkg-config: the C program with the C compiler alone.
find_program(PKG_CONFIG pkg-config REQUIRED)
file(GLOB pcdir ${prefix}/lib*/pkgconfig ${prefix}/lib/*/pkgconfig)
list(JOIN pcdir ":" pcdir)
set(ENV{PKG_CONFIG_PATH} "${pcdir}")
run(${PKG_CONFIG} --cflags --libs walkcompass)
string(STRIP "${run_output}" flags)
separate_arguments(flags UNIX_COMMAND "${flags}")
run(${CC} -std=c99 ${SOURCE_DIR}/examples/heading_per_step.c -o ${WORK}/heading_pc ${flags})
run(${WORK}/heading_pc ${SAMPLE} 45.218 5.807 0.2 2026.5)
check_headings("pkg-config C program" "${run_output}")
