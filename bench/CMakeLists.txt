# Benchmarks (built with -DSKEWFRAME_BUILD_BENCH=ON; scripts/bench turns it on).
# The end-to-end benchmark is bench/run_bench.py (driven by scripts/bench); this folder
# builds the Google Benchmark micro-benchmarks of the energies.
find_package(benchmark REQUIRED)

add_executable(skewframe_energy_bench micro/energy_bench.cpp)
target_link_libraries(skewframe_energy_bench PRIVATE skewframe_lib benchmark::benchmark)
target_compile_definitions(skewframe_energy_bench PRIVATE
  SKEWFRAME_BENCH_MODELS="${CMAKE_CURRENT_SOURCE_DIR}/models")
set_target_properties(skewframe_energy_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
