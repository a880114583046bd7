# libFuzzer targets, one per reader (configured by scripts/fuzz with
# -DSKEWFRAME_FUZZ=ON and clang). They link a small library of just the readers, the
# mesh checks and the constraints parsers, all instrumented (see the top CMakeLists).
file(GLOB FUZZ_LIB_SOURCES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/src/skewframe/core/*.cpp
  ${PROJECT_SOURCE_DIR}/src/skewframe/mesh/*.cpp
  ${PROJECT_SOURCE_DIR}/src/skewframe/io/read_*.cpp
  ${PROJECT_SOURCE_DIR}/src/skewframe/io/gmsh_session.cpp
  ${PROJECT_SOURCE_DIR}/src/skewframe/field/constraints_*.cpp)
add_library(skewframe_fuzz_lib STATIC ${FUZZ_LIB_SOURCES})
target_include_directories(skewframe_fuzz_lib PUBLIC ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR})
target_link_libraries(skewframe_fuzz_lib PUBLIC Eigen3::Eigen Gmsh::Gmsh)

set(SKEWFRAME_FUZZ_TARGETS msh medit obj off vtk stl constraints_2d constraints_3d)
foreach(t ${SKEWFRAME_FUZZ_TARGETS})
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE skewframe_fuzz_lib)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endforeach()
add_custom_target(fuzz_all)
foreach(t ${SKEWFRAME_FUZZ_TARGETS})
  add_dependencies(fuzz_all fuzz_${t})
endforeach()
