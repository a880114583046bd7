# Benchmarks (built with -DSKEWFRAME_BUILD_BENCH=ON; scripts/bench turns it on).
# The end-to-end benchmark is bench/run_bench.py (driven by scripts/bench); this folder
# builds the Google Benchmark micro-benchmarks of the energies.
find_package(benchmark REQUIRED)

add_executable(skewframe_energy_bench micro/energy_bench.cpp)
target_link_libraries(skewframe_energy_bench PRIVATE skewframe_lib benchmark::benchmark)
target_compile_definitions(skewframe_energy_bench PRIVATE
  SKEWFRAME_BENCH_MODELS="${CMAKE_CURRENT_SOURCE_DIR}/models")
set_target_properties(skewframe_energy_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)

# A cheap check that the benchmark machinery works (about 10 s): bench/run_bench.py
# --smoke meshes the plate at about 1.5k triangles (and bends a copy), runs the default solver on both and
# writes the CSV, Markdown and plot into build/bench-smoke/. Registered only when a
# python3 is there; this whole folder is built only with SKEWFRAME_BUILD_BENCH=ON
# (scripts/bench), so CI (default OFF) never runs it.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  enable_testing()
  add_test(NAME bench_smoke
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/run_bench.py --smoke
                   --build-dir ${CMAKE_BINARY_DIR} -o ${CMAKE_BINARY_DIR}/bench-smoke)
  set_tests_properties(bench_smoke PROPERTIES TIMEOUT 120)
endif()
