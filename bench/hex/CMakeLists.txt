# bench/hex: our hex meshes against gmsh's (tet-to-hex subdivision, Mesh.SubdivisionAlgorithm 2,
# and 3D recombination, Mesh.Recombine3DAll) on the same models, measured by the same code.
add_executable(hex_compare hex_compare.cpp)
target_link_libraries(hex_compare PRIVATE skewframe_lib)
set_target_properties(hex_compare PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
