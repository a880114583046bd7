# The Python module: skewframe/_core (the bindings, src/module.cpp) beside the package's
# Python files, copied from skewframe/ into ${CMAKE_BINARY_DIR}/python/skewframe/, so
# that ${CMAKE_BINARY_DIR}/python on sys.path (scripts/build writes a .pth file naming
# it) makes `import skewframe` work. Debian's /usr/bin/python3 is used when present.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3 COMPONENTS Interpreter Development.Module)
if(Python_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "skewframe: pybind11 or the Python headers not found: no Python module (scripts/build installs pybind11-dev)")
  return()
endif()

set(SKEWFRAME_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
pybind11_add_module(skewframe_python src/module.cpp)
target_link_libraries(skewframe_python PRIVATE skewframe_lib)
target_compile_definitions(skewframe_python PRIVATE SKEWFRAME_VERSION="${PROJECT_VERSION}")
target_compile_options(skewframe_python PRIVATE -Wall -Wextra)
set_target_properties(skewframe_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${SKEWFRAME_PYTHON_DIR}/skewframe)

file(GLOB SKEWFRAME_PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/skewframe/*.py)
foreach(f ${SKEWFRAME_PY_FILES})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${SKEWFRAME_PYTHON_DIR}/skewframe/${name} COPYONLY)
endforeach()

if(SKEWFRAME_BUILD_TESTS)
  # pytest: the module against the CLI, on small meshes (python/tests).
  add_test(NAME python_tests
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python_tests PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${SKEWFRAME_PYTHON_DIR};SKEWFRAME_CLI=$<TARGET_FILE:skewframe>;SKEWFRAME_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg")
  # The example of examples/ runs as the README shows it.
  add_test(NAME python_example
           COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/step_field.py ${CMAKE_CURRENT_BINARY_DIR}/example_out
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python_example PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${SKEWFRAME_PYTHON_DIR};MPLBACKEND=Agg")
endif()
