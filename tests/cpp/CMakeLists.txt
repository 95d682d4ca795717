add_executable(bixels_tests test_main.cpp)
target_link_libraries(bixels_tests PRIVATE bixels)
add_test(NAME bixels_tests COMMAND bixels_tests)
