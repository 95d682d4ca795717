# The bixels C++ library: its API under include/bixels/, one concept per file under src/,
# grouped by what each serves: model/ (image, tile, patch, evaluate), display/ (render and
# the display operator), make/ (inverting the display), boundaries/ (rasterize, graph, labels,
# SVG), resample/ (resize, warp, maps), io/ (EXR files), detail/ (helpers several share).
# Private headers are included by their path below src/.
file(GLOB_RECURSE bixels_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# The SVG boundary reader (svg_reader.hpp) needs SVG++ (header-only, with Boost) and libxml2:
# optional for C++-only builds, required with the Python module.
find_package(LibXml2 QUIET)
find_package(Boost CONFIG QUIET)
find_path(SVGPP_INCLUDE_DIR svgpp/svgpp.hpp)
if(LibXml2_FOUND AND Boost_FOUND AND SVGPP_INCLUDE_DIR)
  set(BIXELS_SVG_READER ON)
  message(STATUS "bixels: building the SVG boundary reader (SVG++ in ${SVGPP_INCLUDE_DIR}, libxml2)")
elseif(BIXELS_PYTHON)
  # bixels.svg reads SVG boundaries with this reader: the Python package cannot go without it.
  set(missing)
  if(NOT SVGPP_INCLUDE_DIR)
    list(APPEND missing "SVG++ (libsvgpp-dev)")
  endif()
  if(NOT Boost_FOUND)
    list(APPEND missing "Boost (libboost-dev)")
  endif()
  if(NOT LibXml2_FOUND)
    list(APPEND missing "libxml2 (libxml2-dev)")
  endif()
  list(JOIN missing ", " missing)
  message(FATAL_ERROR "bixels: the Python module reads SVG boundaries with the C++ SVG reader, which "
    "needs SVG++, Boost and libxml2; not found: ${missing}. On Debian or Ubuntu: "
    "apt-get install libsvgpp-dev libboost-dev libxml2-dev")
else()
  set(BIXELS_SVG_READER OFF)
  list(FILTER bixels_sources EXCLUDE REGEX "/svg_[a-z_]*\\.cpp$")
  message(WARNING "bixels: SVG++, Boost or libxml2 not found (Debian: apt-get install libsvgpp-dev "
    "libboost-dev libxml2-dev); the C++ SVG reader is not built, and the OpenImageIO plugin cannot "
    "take bixel:boundaries.")
endif()
set(BIXELS_SVG_READER ${BIXELS_SVG_READER} PARENT_SCOPE)
add_library(bixels STATIC ${bixels_sources})
add_library(Bixels::bixels ALIAS bixels)
target_include_directories(bixels PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(bixels PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(bixels PUBLIC Threads::Threads)
# Bixel files are OpenEXR files (exr_io.hpp); no OpenEXR type appears in the public headers.
find_package(OpenEXR CONFIG REQUIRED)
target_link_libraries(bixels PRIVATE OpenEXR::OpenEXR)
target_compile_options(bixels PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>)
if(BIXELS_SVG_READER)
  target_compile_definitions(bixels PUBLIC BIXELS_HAS_SVG_READER)
  target_include_directories(bixels PRIVATE ${SVGPP_INCLUDE_DIR})
  target_include_directories(bixels SYSTEM PRIVATE ${Boost_INCLUDE_DIRS})
  target_link_libraries(bixels PRIVATE LibXml2::LibXml2)
endif()

if(NOT SKBUILD)
  install(TARGETS bixels EXPORT BixelsTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/bixels DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
