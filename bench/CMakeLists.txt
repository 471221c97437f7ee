# facetray benchmarks (docs/performance.md). Built with the project when FACETRAY_BUILD_BENCH is ON; run them
# all with bench/run.sh. They are measurements, never tests: nothing here is registered with CTest.
find_package(benchmark QUIET)  # Debian's libbenchmark-dev; only bench_lookup needs it
find_package(nlohmann_json 3 REQUIRED)
find_package(TBB REQUIRED)

# Models, options, clocks, tables and JSON shared by every benchmark.
add_library(facetray_bench_common STATIC common.cpp ray_grid.cpp)
target_include_directories(facetray_bench_common PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(facetray_bench_common PUBLIC FACETRAY_BENCH_DATA="${PROJECT_SOURCE_DIR}/tests/data")
target_link_libraries(facetray_bench_common
  PUBLIC facetray_builder facetray_solver facetray_samples facetray_geometry facetray_dynamics facetray_runtime facetray_reference nlohmann_json::nlohmann_json TBB::tbb
         embree)

# One executable per bench_*.cpp; all land in <build>/bench/ for run.sh.
file(GLOB FACETRAY_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
set(FACETRAY_BENCH_TARGETS "")
foreach(src ${FACETRAY_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  if(name STREQUAL "bench_lookup" AND NOT benchmark_FOUND)
    message(STATUS "Google Benchmark not found (libbenchmark-dev): bench_lookup is not built")
    continue()
  endif()
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE facetray_bench_common)
  if(name STREQUAL "bench_lookup")
    target_link_libraries(${name} PRIVATE benchmark::benchmark)
  endif()
  if(name STREQUAL "bench_cluster")  # runs the command line, under mpirun where MPI was found
    target_compile_definitions(${name} PRIVATE FACETRAY_EXE="$<TARGET_FILE:facetray>")
    if(MPI_C_FOUND AND MPIEXEC_EXECUTABLE)
      target_compile_definitions(${name} PRIVATE FACETRAY_MPIEXEC="${MPIEXEC_EXECUTABLE}")
    endif()
    add_dependencies(${name} facetray)
  endif()
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  list(APPEND FACETRAY_BENCH_TARGETS ${name})
endforeach()

# `cmake --build BUILD --target facetray_bench` builds every benchmark (what run.sh does).
add_custom_target(facetray_bench DEPENDS ${FACETRAY_BENCH_TARGETS})
