# The Python extension bixels._core.
if(NOT pybind11_FOUND)
  find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
  if(NOT pybind11_DIR)
    execute_process(COMMAND ${Python_EXECUTABLE} -m pybind11 --cmakedir
      OUTPUT_VARIABLE pybind11_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
  endif()
  find_package(pybind11 CONFIG REQUIRED)
endif()

# One binding file per concept under src/; each adds its part through a bind_*() call
# declared in src/bindings.hpp and made in src/module.cpp.
file(GLOB binding_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(_core MODULE ${binding_sources})
target_link_libraries(_core PRIVATE bixels)
target_compile_definitions(_core PRIVATE BIXELS_VERSION="${PROJECT_VERSION}")

if(SKBUILD)
  install(TARGETS _core LIBRARY DESTINATION bixels)
else()
  # A developer build lays out an importable package in the build tree:
  # PYTHONPATH=<build>/python python -c "import bixels".
  set(dev_package ${CMAKE_BINARY_DIR}/python/bixels)
  set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${dev_package})
  file(GLOB_RECURSE package_files CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/bixels
    ${CMAKE_CURRENT_SOURCE_DIR}/bixels/*.py ${CMAKE_CURRENT_SOURCE_DIR}/bixels/*.pyi
    ${CMAKE_CURRENT_SOURCE_DIR}/bixels/py.typed ${CMAKE_CURRENT_SOURCE_DIR}/bixels/data/*)
  foreach(f IN LISTS package_files)
    configure_file(bixels/${f} ${dev_package}/${f} COPYONLY)
  endforeach()
endif()
