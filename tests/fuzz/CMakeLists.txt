# Fuzz harnesses. With BIXELS_FUZZ (clang) they link libFuzzer; otherwise each is built with
# replay_main.cpp and CTest runs it over its regression inputs: every crash a fuzzer found
# stays a test.
set(harnesses exr_read evaluate_render rasterize detect refine)
if(BIXELS_SVG_READER)
  list(APPEND harnesses svg_read)
endif()
foreach(name IN LISTS harnesses)
  # The SVG reader's inputs are SVG files, shared with the atheris harness fuzz_svg.py (which
  # reaches the same reader through Python): one folder of them, regressions/svg.
  set(regressions ${name})
  if(name STREQUAL "svg_read")
    set(regressions svg)
  endif()
  if(BIXELS_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${name} fuzz_${name}.cpp replay_main.cpp)
    add_test(NAME fuzz_regressions_${name}
             COMMAND fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${regressions})
    # As libFuzzer's -timeout in scripts/fuzz.sh, for the whole folder: work bombs fail.
    set_tests_properties(fuzz_regressions_${name} PROPERTIES TIMEOUT 120)
  endif()
  target_link_libraries(fuzz_${name} PRIVATE bixels)
endforeach()
