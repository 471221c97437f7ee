# The `facetray` Python module (pybind11 + numpy), docs/python.md. Optional: skipped with a message when Python
# development files or pybind11 are missing, so the C++ project always builds.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)  # the interpreter with numpy (see docs/python.md)
endif()
find_package(Python3 COMPONENTS Interpreter Development)
if(NOT Python3_FOUND)
  message(STATUS "facetray Python module: skipped (Python3 interpreter + development files not found)")
  return()
endif()
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "facetray Python module: skipped (pybind11 not found; Debian: pybind11-dev python3-pybind11)")
  return()
endif()

pybind11_add_module(facetray_python MODULE facetray_py.cpp)
set_target_properties(facetray_python PROPERTIES
  OUTPUT_NAME facetray
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(facetray_python PRIVATE facetray_solver facetray_geometry facetray_runtime)
message(STATUS "facetray Python module: ${CMAKE_BINARY_DIR}/python (Python ${Python3_VERSION})")

if(NOT (FACETRAY_BUILD_TESTS AND TARGET facetray))
  return()
endif()
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, numpy"
                RESULT_VARIABLE FACETRAY_PYTEST_MISSING OUTPUT_QUIET ERROR_QUIET)
if(FACETRAY_PYTEST_MISSING)
  message(STATUS "facetray Python tests: skipped (pytest or numpy not importable by ${Python3_EXECUTABLE})")
  return()
endif()
# The export-format tests in the same folder are their own CTest tests (tests/extra.cmake): not run twice here.
add_test(NAME python_facetray
  COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python
          --ignore=${PROJECT_SOURCE_DIR}/tests/python/test_basilisk_export.py
          --ignore=${PROJECT_SOURCE_DIR}/tests/python/test_netcdf_export.py
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set(FACETRAY_PYTEST_ENV "PYTHONPATH=${CMAKE_BINARY_DIR}/python;FACETRAY_EXE=$<TARGET_FILE:facetray>;FACETRAY_TEST_DATA=${PROJECT_SOURCE_DIR}/tests/data")
if(FACETRAY_SANITIZE)
  # The instrumented module runs in an uninstrumented interpreter: the ASan runtime is preloaded, and the
  # interpreter's own never-freed start-up allocations are not leak reports.
  # libstdc++ is preloaded too: without it in the process first, ASan's __cxa_throw interceptor finds no real
  # function and aborts on the module's first C++ exception.
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE asan OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so OUTPUT_VARIABLE stdcxx OUTPUT_STRIP_TRAILING_WHITESPACE)
  list(APPEND FACETRAY_PYTEST_ENV "LD_PRELOAD=${asan}:${stdcxx}" "ASAN_OPTIONS=detect_leaks=0")
endif()
set_tests_properties(python_facetray PROPERTIES ENVIRONMENT "${FACETRAY_PYTEST_ENV}" TIMEOUT 600 LABELS python)
