# C++ unit tests (GoogleTest, from Debian's libgtest-dev), run by CTest.

find_package(GTest CONFIG)
if(NOT GTest_FOUND)
  message(STATUS "bixels: GoogleTest not found (apt-get install libgtest-dev); C++ tests not built")
  return()
endif()
include(GoogleTest)

file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
list(FILTER test_sources EXCLUDE REGEX "/test_plugin_[^/]*\\.cpp$")
add_executable(bixels_tests ${test_sources})
# OpenEXR directly too: test_exr_io.cpp writes files the bixel writer never would.
find_package(OpenEXR CONFIG REQUIRED)
target_link_libraries(bixels_tests PRIVATE bixels OpenEXR::OpenEXR GTest::gtest_main)
gtest_discover_tests(bixels_tests DISCOVERY_TIMEOUT 60)

# The OpenImageIO plugin through OpenImageIO itself (test_plugin_*.cpp), when it is built:
# built after the plugin, which it loads from the plugin's own folder.
if(TARGET bixel_imageio)
  file(GLOB plugin_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_plugin_*.cpp)
  add_executable(bixels_plugin_tests ${plugin_test_sources})
  target_link_libraries(bixels_plugin_tests PRIVATE bixels OpenImageIO::OpenImageIO GTest::gtest_main
    Threads::Threads)
  target_compile_definitions(bixels_plugin_tests PRIVATE
    BIXELS_PLUGIN_DIR="$<TARGET_FILE_DIR:bixel_imageio>")
  add_dependencies(bixels_plugin_tests bixel_imageio)
  gtest_discover_tests(bixels_plugin_tests DISCOVERY_TIMEOUT 60)
endif()
