# The bixels C++ library: one concept per file under src/, its API under include/bixels/.
file(GLOB bixels_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(bixels STATIC ${bixels_sources})
add_library(Bixels::bixels ALIAS bixels)
target_include_directories(bixels PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(bixels PUBLIC Threads::Threads)
# Bixel files are OpenEXR files (exr_io.hpp); no OpenEXR type appears in the public headers.
find_package(OpenEXR CONFIG REQUIRED)
target_link_libraries(bixels PRIVATE OpenEXR::OpenEXR)
target_compile_options(bixels PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>)

if(NOT SKBUILD)
  install(TARGETS bixels EXPORT BixelsTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/bixels DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
