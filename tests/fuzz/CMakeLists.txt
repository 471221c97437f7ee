# libFuzzer harnesses, one per reader (docs/reliability.md). Configured by scripts/fuzz.sh with clang-16 and
# FACETRAY_FUZZ=ON, which also instruments every facetray library (-fsanitize=fuzzer-no-link,address,undefined).
set(FACETRAY_FUZZ_TARGETS obj mesh model spad csv exr environment directions checkpoint shard)
foreach(name ${FACETRAY_FUZZ_TARGETS})
  add_executable(fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cpp)
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(fuzz_${name} PRIVATE facetray_builder facetray_geometry facetray_runtime)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endforeach()
target_sources(fuzz_directions PRIVATE ${PROJECT_SOURCE_DIR}/cli/directions.cpp)
list(TRANSFORM FACETRAY_FUZZ_TARGETS PREPEND fuzz_)
add_custom_target(facetray_fuzz DEPENDS ${FACETRAY_FUZZ_TARGETS})
