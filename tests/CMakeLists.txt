find_package(GTest REQUIRED)
include(GoogleTest)

# Shared helpers for tests (generated domains, temporary folders).
file(GLOB TEST_SUPPORT_SOURCES CONFIGURE_DEPENDS support/*.cpp)
add_library(skewframe_test_support STATIC ${TEST_SUPPORT_SOURCES})
target_include_directories(skewframe_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_package(ZLIB REQUIRED)  # support/vtk_read.cpp decodes the binary VTK files
target_link_libraries(skewframe_test_support PUBLIC skewframe_lib GTest::gtest ZLIB::ZLIB)

# Sanitized builds run several times slower.
if(SKEWFRAME_SANITIZE)
  set(SKEWFRAME_TEST_TIMEOUT 3000)
else()
  set(SKEWFRAME_TEST_TIMEOUT 600)
endif()

# One test executable per test file: tests/<stage>/<name>_test.cpp.
file(GLOB_RECURSE TEST_SOURCES CONFIGURE_DEPENDS */*_test.cpp)
foreach(src ${TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE skewframe_test_support GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    SKEWFRAME_CLI="$<TARGET_FILE:skewframe>"
    SKEWFRAME_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${name} skewframe)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT ${SKEWFRAME_TEST_TIMEOUT})
endforeach()
