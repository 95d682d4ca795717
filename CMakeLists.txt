cmake_minimum_required(VERSION 3.20)
project(Bixels VERSION 0.1.0 LANGUAGES CXX)

# Options. A plain `cmake -S . -B build` builds the C++ library (and, when OpenImageIO's
# development files are found, the plugin) for C++ users; scikit-build-core turns on the
# Python bindings.
option(BIXELS_PYTHON "Build the Python module bixels._core" ${SKBUILD})
option(BIXELS_TESTS "Build the C++ tests (run by CTest)" ${PROJECT_IS_TOP_LEVEL})
option(BIXELS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BIXELS_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang; implies the sanitizers)" OFF)
option(BIXELS_OIIO_PLUGIN "Build the OpenImageIO plugin bixel.imageio.so (when OpenImageIO is found)" ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(BIXELS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "BIXELS_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
  set(BIXELS_SANITIZE ON)
endif()
if(BIXELS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
find_package(Threads REQUIRED)

add_subdirectory(cpp)

if(BIXELS_OIIO_PLUGIN)
  add_subdirectory(oiio_plugin)
endif()

if(BIXELS_PYTHON)
  add_subdirectory(python)
endif()

if(BIXELS_TESTS OR BIXELS_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
if(BIXELS_TESTS)
  add_subdirectory(tests/cpp)
endif()

# The CMake package: find_package(Bixels CONFIG) gives Bixels::bixels.
include(CMakePackageConfigHelpers)
set(BIXELS_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/Bixels)
configure_package_config_file(cmake/BixelsConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/BixelsConfig.cmake INSTALL_DESTINATION ${BIXELS_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/BixelsConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
if(NOT SKBUILD)
  install(EXPORT BixelsTargets NAMESPACE Bixels:: DESTINATION ${BIXELS_CMAKE_DIR})
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/BixelsConfig.cmake
    ${CMAKE_CURRENT_BINARY_DIR}/BixelsConfigVersion.cmake DESTINATION ${BIXELS_CMAKE_DIR})
endif()
