# Benchmarks (Google Benchmark): scripts/bench.sh builds them in Release, runs them and writes the
# table of docs/research/speed.md.
find_package(benchmark REQUIRED)

add_executable(walkcompass_bench pipeline_bench.cpp alloc_counter.cpp)
target_link_libraries(walkcompass_bench PRIVATE walkcompass benchmark::benchmark)
target_compile_options(walkcompass_bench PRIVATE ${WALKCOMPASS_WARNINGS})

# The floor of `walkcompass run`: reading and parsing a trace directory only.
add_executable(walkcompass_read_bench read_trace_bench.cpp)
target_link_libraries(walkcompass_read_bench PRIVATE walkcompass)
target_compile_options(walkcompass_read_bench PRIVATE ${WALKCOMPASS_WARNINGS})
