# The C API (include/walkcompass/walkcompass.h) from plain C: its events on the bundled recordings
# must be those of the C++ API, and bad arguments must give error codes. Label "capi".

# The test program is C99, strict: it also checks that the header is valid C.
add_executable(walkcompass_c_api_test c_api_test.c)
set_target_properties(walkcompass_c_api_test PROPERTIES
  C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(walkcompass_c_api_test PRIVATE walkcompass)
target_compile_options(walkcompass_c_api_test PRIVATE ${WALKCOMPASS_WARNINGS})
if(NOT WIN32)
  target_link_libraries(walkcompass_c_api_test PRIVATE m)
endif()

# C++ side: the reference events and the comparer.
add_executable(walkcompass_reference_events reference_events.cpp)
target_link_libraries(walkcompass_reference_events PRIVATE walkcompass)
target_compile_options(walkcompass_reference_events PRIVATE ${WALKCOMPASS_WARNINGS})
add_executable(walkcompass_compare_events compare_events.cpp)
target_compile_options(walkcompass_compare_events PRIVATE ${WALKCOMPASS_WARNINGS})

# One case per (trace, settings): reference (C++), C run, comparison.
function(walkcompass_capi_case name trace)
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/${name})
  file(MAKE_DIRECTORY ${dir})
  add_test(NAME capi.${name}.reference
    COMMAND walkcompass_reference_events ${trace} ${dir}/reference.txt ${ARGN})
  add_test(NAME capi.${name}.c_events
    COMMAND walkcompass_c_api_test events ${trace} ${dir}/c_api.txt ${ARGN})
  add_test(NAME capi.${name}.compare
    COMMAND walkcompass_compare_events ${dir}/reference.txt ${dir}/c_api.txt)
  set_tests_properties(capi.${name}.reference PROPERTIES LABELS capi
    FIXTURES_SETUP capi_${name}_ref)
  set_tests_properties(capi.${name}.c_events PROPERTIES LABELS capi
    FIXTURES_SETUP capi_${name}_c)
  set_tests_properties(capi.${name}.compare PROPERTIES LABELS capi
    FIXTURES_REQUIRED "capi_${name}_ref;capi_${name}_c"
    PASS_REGULAR_EXPRESSION "events identical")
endfunction()

walkcompass_capi_case(sample ${PROJECT_SOURCE_DIR}/data/sample)
walkcompass_capi_case(sample_pocket_paper ${PROJECT_SOURCE_DIR}/data/sample
  --placement pocket --method paper)
walkcompass_capi_case(inria_palm ${PROJECT_SOURCE_DIR}/data/fixtures/inria-iphone5-palm
  --placement palm)
# Another north source and a site (true north from the WMM: declination, field, dip).
walkcompass_capi_case(inria_palm_tracking_site ${PROJECT_SOURCE_DIR}/data/fixtures/inria-iphone5-palm
  --placement palm --north tracking --site 45.218,5.807,0.2,2026.5)

add_test(NAME capi.bad_arguments COMMAND walkcompass_c_api_test bad-args)
set_tests_properties(capi.bad_arguments PROPERTIES LABELS capi
  PASS_REGULAR_EXPRESSION "all checks passed")
