# Examples: a C++ and a C program that print the heading at every heel strike of the bundled
# sample; built with the project and run as tests (label "examples"). The install test
# (tests/install/) builds the same two sources against the installed package.
add_executable(walkcompass_example_cpp heading_per_step.cpp)
target_link_libraries(walkcompass_example_cpp PRIVATE walkcompass::walkcompass)
target_compile_options(walkcompass_example_cpp PRIVATE ${WALKCOMPASS_WARNINGS})

# The C program links the core alone (no I/O library): it shows that the C API and the streaming
# core need nothing else.
add_executable(walkcompass_example_c heading_per_step.c)
set_target_properties(walkcompass_example_c PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
  C_EXTENSIONS OFF)
target_link_libraries(walkcompass_example_c PRIVATE walkcompass::core)
target_compile_options(walkcompass_example_c PRIVATE ${WALKCOMPASS_WARNINGS})

if(WALKCOMPASS_BUILD_TESTS)
  set(sample ${PROJECT_SOURCE_DIR}/data/sample)
  # The sample's site (meta.json): Grenoble, 200 m, 2026.5 for the C program's true north.
  add_test(NAME examples.cpp COMMAND walkcompass_example_cpp ${sample})
  add_test(NAME examples.c COMMAND walkcompass_example_c ${sample} 45.218 5.807 0.2 2026.5)
  # A header and headings in [0, 360) with one decimal, at least ten of them.
  string(REPEAT "[0-9]+\\.[0-9]+,[0-9]+\\.[0-9]\n" 10 ten_headings)
  set_tests_properties(examples.cpp examples.c PROPERTIES LABELS examples
    PASS_REGULAR_EXPRESSION "^t_s,heading_deg\n${ten_headings}")
endif()
