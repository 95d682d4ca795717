# C++ unit tests (GoogleTest, from Debian's libgtest-dev), run by CTest.
find_package(GTest CONFIG)
if(NOT GTest_FOUND)
  message(STATUS "bixels: GoogleTest not found (apt-get install libgtest-dev); C++ tests not built")
  return()
endif()
include(GoogleTest)

file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(bixels_tests ${test_sources})
target_link_libraries(bixels_tests PRIVATE bixels GTest::gtest_main)
gtest_discover_tests(bixels_tests DISCOVERY_TIMEOUT 60)
