# bench/quad: our quad meshes against gmsh's (Frontal-Delaunay for quads + blossom
# full-quad recombination) on the same domains, measured by the same code.
add_executable(quad_compare quad_compare.cpp)
target_link_libraries(quad_compare PRIVATE skewframe_lib)
set_target_properties(quad_compare PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
