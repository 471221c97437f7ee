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

# The export formats read back by their consumers' readers: Basilisk's XML through xml.etree (standard library),
# NetCDF through xarray + netCDF4. Only the CLI is needed, not the Python module; the interpreter is the one with
# Debian's numpy and xarray. A missing xarray marks the NetCDF test skipped (CI installs it: scripts/setup.sh).
if(TARGET facetray)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest"
                    RESULT_VARIABLE FACETRAY_EXPORT_PYTEST_MISSING OUTPUT_QUIET ERROR_QUIET)
  endif()
  if(NOT Python3_Interpreter_FOUND OR FACETRAY_EXPORT_PYTEST_MISSING)
    message(STATUS "facetray export-format tests: skipped (pytest not importable by ${Python3_EXECUTABLE})")
  else()
    foreach(name basilisk_export netcdf_export)
      add_test(NAME python_${name}
        COMMAND ${Python3_EXECUTABLE} -m pytest -q -rs -p no:cacheprovider
                ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${name}.py
        WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
      set_tests_properties(python_${name} PROPERTIES TIMEOUT 600 LABELS python ENVIRONMENT
        "FACETRAY_EXE=$<TARGET_FILE:facetray>;FACETRAY_TEST_DATA=${FACETRAY_TEST_DATA};FACETRAY_NETCDF=$<BOOL:${FACETRAY_HAS_NETCDF}>")
    endforeach()
    set_tests_properties(python_netcdf_export PROPERTIES SKIP_REGULAR_EXPRESSION "xarray/netCDF4 not importable")
  endif()
endif()

# STEP/IGES: the import tests write their files with OpenCASCADE, so the suites that hold them link it too; without
# it they build the refusal test instead (FACETRAY_TEST_OCCT unset).
if(FACETRAY_OCCT)
  foreach(suite test_geometry test_solver test_cli)
    if(TARGET ${suite})
      target_compile_definitions(${suite} PRIVATE FACETRAY_TEST_OCCT=1)
      target_include_directories(${suite} SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
      target_link_libraries(${suite} PRIVATE ${FACETRAY_OCCT_LIBS} TKPrim TKBO)
    endif()
  endforeach()
endif()
