# A separate project using an installed bixels: what a C++ user writes.
cmake_minimum_required(VERSION 3.20)
project(bixels_consumer LANGUAGES CXX)
find_package(Bixels CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE Bixels::bixels)
