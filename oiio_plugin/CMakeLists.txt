# The OpenImageIO plugin bixel.imageio.so: every OpenImageIO application (oiiotool, iinfo,
# idiff, ...) reads and writes .bxl files through it. Built against the system OpenImageIO
# (Debian: libopenimageio-dev); without it the rest of the project builds on.
find_package(OpenImageIO CONFIG QUIET)
if(NOT OpenImageIO_FOUND)
  message(WARNING "bixels: OpenImageIO development files not found (Debian: apt-get install "
    "libopenimageio-dev); the OpenImageIO plugin bixel.imageio.so is not built.")
  return()
endif()
message(STATUS "bixels: building the OpenImageIO plugin for OpenImageIO ${OpenImageIO_VERSION}")

# Debian 12's OpenImageIO config names /usr/include/opencv4 as an include folder; CMake
# refuses to generate when it is missing, and the plugin needs nothing from OpenCV.
foreach(property INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
  get_target_property(dirs OpenImageIO::OpenImageIO ${property})
  if(dirs)
    set(existing "")
    foreach(dir IN LISTS dirs)
      if(EXISTS "${dir}" OR dir MATCHES "^\\$<")
        list(APPEND existing "${dir}")
      endif()
    endforeach()
    set_target_properties(OpenImageIO::OpenImageIO PROPERTIES ${property} "${existing}")
  endif()
endforeach()
# tests/cpp links OpenImageIO too (the plugin's thread-safety test).
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES IMPORTED_GLOBAL TRUE)

add_library(bixel_imageio MODULE plugin.cpp bixel_input.cpp bixel_output.cpp)
set_target_properties(bixel_imageio PROPERTIES PREFIX "" OUTPUT_NAME "bixel.imageio" SUFFIX ".so"
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(bixel_imageio PRIVATE bixels OpenImageIO::OpenImageIO)
target_compile_definitions(bixel_imageio PRIVATE BIXELS_VERSION="${PROJECT_VERSION}")
target_compile_options(bixel_imageio PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>)
# OpenImageIO skips a plugin that fails to load without a word, so an unresolved symbol must
# fail the build instead; the static bixels library stays private to the plugin.
# The library's thread pool lives for the process, its threads waiting in the plugin's code:
# the plugin must stay mapped when OpenImageIO closes it at exit (nodelete).
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  target_link_options(bixel_imageio PRIVATE -Wl,--no-undefined -Wl,--exclude-libs,ALL -Wl,-z,nodelete)
endif()

if(SKBUILD)
  # The wheel: bixels/plugins/, the folder bixels.plugin_path() names.
  install(TARGETS bixel_imageio LIBRARY DESTINATION bixels/plugins)
else()
  # A developer build puts it into the package tree python/CMakeLists.txt lays out, so that
  # PYTHONPATH=<build>/python makes bixels.plugin_path() find it.
  set_target_properties(bixel_imageio PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/bixels/plugins)
  # `cmake --install` puts it into <prefix>/lib/OpenImageIO-plugins (for example
  # /usr/local/lib/OpenImageIO-plugins): add that folder to OIIO_LIBRARY_PATH (OpenImageIO
  # 2.x) or OPENIMAGEIO_PLUGIN_PATH (3.x).
  install(TARGETS bixel_imageio LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/OpenImageIO-plugins)
endif()
