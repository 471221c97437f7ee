find_package(GTest REQUIRED)
include(GoogleTest)

set(FACETRAY_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)

# One test executable per source folder, mirroring the layout; each globs its own folder.
function(facetray_test_suite folder)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  add_executable(test_${folder} ${srcs})
  target_link_libraries(test_${folder} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_${folder} PRIVATE
    FACETRAY_TEST_DATA="${FACETRAY_TEST_DATA}"
    FACETRAY_EXE="$<TARGET_FILE:facetray>")
  add_dependencies(test_${folder} facetray)  # CLI tests run the binary
  gtest_discover_tests(test_${folder} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

facetray_test_suite(geometry facetray_geometry)
facetray_test_suite(samples facetray_samples facetray_geometry nlohmann_json::nlohmann_json)
facetray_test_suite(solver facetray_solver facetray_samples facetray_reference)
facetray_test_suite(builder facetray_builder facetray_solver facetray_samples)
facetray_test_suite(reference facetray_reference facetray_samples facetray_geometry)
facetray_test_suite(tables facetray_runtime)
facetray_test_suite(environment facetray_runtime)
facetray_test_suite(dynamics facetray_dynamics tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
facetray_test_suite(cli facetray_runtime nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/extra.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/extra.cmake)
endif()
