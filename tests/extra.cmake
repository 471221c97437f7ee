# Tests that need more than the per-folder GoogleTest glob (included by tests/CMakeLists.txt).

# The C API test is a real C translation unit (C99), linked into test_tables and driven by test_c_api_compare.cpp.
if(TARGET test_tables)
  target_sources(test_tables PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tables/test_c_api.c)
  set_target_properties(test_tables PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_include_directories(test_tables PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # test_cli_table.cpp runs `facetray query` / `facetray info`.
  if(TARGET facetray)
    add_dependencies(test_tables facetray)
  endif()
endif()

# Install the current build into a temp prefix, then build and run a consumer with find_package(facetray).
add_test(NAME install_find_package_consumer
  COMMAND ${CMAKE_COMMAND}
    -DFACETRAY_BUILD_DIR=${CMAKE_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_consumer
    -DCMAKE_GENERATOR=${CMAKE_GENERATOR}
    -DCONFIG=$<CONFIG>
    -DCONSUMER_FLAGS=$<$<BOOL:${FACETRAY_SANITIZE}>:-fsanitize=address,undefined>
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run_install_test.cmake)
set_tests_properties(install_find_package_consumer PROPERTIES TIMEOUT 600 LABELS install)

# The MPI build is tested through mpirun when this facetray has it (scripts/setup.sh installs Open MPI).
if(TARGET test_cli AND MPI_C_FOUND AND MPIEXEC_EXECUTABLE)
  target_compile_definitions(test_cli PRIVATE FACETRAY_MPIEXEC="${MPIEXEC_EXECUTABLE}")
elseif(TARGET test_cli)
  message(STATUS "facetray: no MPI: the mpirun tests are not built (the refusal without MPI is tested instead)")
endif()
