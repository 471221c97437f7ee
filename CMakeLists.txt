cmake_minimum_required(VERSION 3.25)
project(facetray VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FACETRAY_BUILD_TESTS "Build the test suite" ON)
option(FACETRAY_BUILD_BENCH "Build the benchmarks" ON)
option(FACETRAY_BUILD_PYTHON "Build the Python module" ON)
option(FACETRAY_FUZZ "Build the libFuzzer harnesses (clang; scripts/fuzz.sh)" OFF)
option(FACETRAY_RUNTIME_ONLY "Build only the light runtime library (Eigen + OpenEXR)" OFF)

include(GNUInstallDirs)
option(FACETRAY_SANITIZE "Build everything with ASan + UBSan (scripts/sanitize.sh)" OFF)
if(FACETRAY_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(FACETRAY_SANITIZED=1)  # tests shrink their slowest loops, visibly
endif()
option(FACETRAY_SANITIZE_THREAD "Build everything with ThreadSanitizer (scripts/tsan.sh)" OFF)
if(FACETRAY_SANITIZE_THREAD)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
  add_compile_definitions(FACETRAY_SANITIZED=1)
endif()
if(FACETRAY_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FACETRAY_FUZZ needs clang (libFuzzer): configure with CMAKE_CXX_COMPILER=clang++-16")
  endif()
  # Every facetray library is instrumented for coverage and the sanitizers; the harnesses add the fuzzer main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -g -O1)
  add_link_options(-fsanitize=address,undefined)
endif()
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenEXR 3 REQUIRED)
find_package(Threads REQUIRED)

# --- the light runtime: tables + environment models; Eigen and OpenEXR only, never Embree or TBB
file(GLOB FACETRAY_RUNTIME_SOURCES CONFIGURE_DEPENDS tables/*.cpp environment/*.cpp)
add_library(facetray_runtime ${FACETRAY_RUNTIME_SOURCES})
add_library(facetray::runtime ALIAS facetray_runtime)
set_target_properties(facetray_runtime PROPERTIES EXPORT_NAME runtime OUTPUT_NAME facetray_runtime)
target_include_directories(facetray_runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(facetray_runtime PUBLIC Eigen3::Eigen OpenEXR::OpenEXR)
# No fused multiply-add contraction: the AVX-512 query kernels (target attribute, FMA available) must round like
# the SSE2 ones, so that results do not depend on the CPU (docs/runtime.md, "Speed").
target_compile_options(facetray_runtime PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>)
configure_file(cmake/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/facetray/version.hpp @ONLY)

# --- dynamics: rigid-body attitude motion (Boost.Odeint, header-only); beside environment, above tables; never
# Embree, the solver or geometry. Not installed (cmake/install.cmake ships facetray::runtime alone); a runtime-only
# build skips it when Boost is missing, so that build still needs Eigen and OpenEXR only.
if(FACETRAY_RUNTIME_ONLY)
  find_package(Boost 1.74 QUIET)
else()
  find_package(Boost 1.74 REQUIRED)
endif()
if(Boost_FOUND)
  file(GLOB FACETRAY_DYNAMICS_SOURCES CONFIGURE_DEPENDS dynamics/*.cpp)
  add_library(facetray_dynamics ${FACETRAY_DYNAMICS_SOURCES})
  add_library(facetray::dynamics ALIAS facetray_dynamics)
  set_target_properties(facetray_dynamics PROPERTIES EXPORT_NAME dynamics OUTPUT_NAME facetray_dynamics)
  target_link_libraries(facetray_dynamics PUBLIC facetray_runtime Boost::headers)
endif()

if(NOT FACETRAY_RUNTIME_ONLY)
  find_package(embree 3 REQUIRED)
  find_package(TBB REQUIRED)
  find_package(assimp REQUIRED)
  find_package(tomlplusplus REQUIRED)
  find_package(CLI11 REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  find_package(draco REQUIRED)
  find_package(PNG REQUIRED)
  find_path(TINYGLTF_INCLUDE_DIR tiny_gltf.h REQUIRED)

  # --- geometry: model files, mesh import, checks, Embree scene
  # STEP/IGES through OpenCASCADE is optional: without it such meshes are refused clearly (docs/step-iges.md).
  option(FACETRAY_WITH_OCCT "Read STEP and IGES through OpenCASCADE when it is found" ON)
  set(FACETRAY_OCCT OFF)
  if(FACETRAY_WITH_OCCT)
    # OpenCASCADE's config appends RelWithDebInfo compile definitions to this folder; keep them out of ours.
    get_directory_property(_facetray_defs COMPILE_DEFINITIONS)
    find_package(OpenCASCADE CONFIG QUIET COMPONENTS FoundationClasses ModelingData ModelingAlgorithms
                 Visualization ApplicationFramework DataExchange)
    set_directory_properties(PROPERTIES COMPILE_DEFINITIONS "${_facetray_defs}")
    if(OpenCASCADE_FOUND AND TARGET TKXDESTEP AND TARGET TKXDEIGES AND TARGET TKMesh)
      set(FACETRAY_OCCT ON)
    endif()
  endif()
  # The toolkits the import uses, PRIVATE to facetray_geometry (the tests add TKPrim for their primitives).
  set(FACETRAY_OCCT_LIBS TKXDESTEP TKXDEIGES TKXCAF TKLCAF TKCAF TKMesh TKBRep TKTopAlgo TKG3d TKMath TKernel
      TKGeomBase TKGeomAlgo TKSTEP TKIGES TKXSBase)
  file(GLOB FACETRAY_GEOMETRY_SOURCES CONFIGURE_DEPENDS geometry/*.cpp)
  if(FACETRAY_OCCT)
    list(REMOVE_ITEM FACETRAY_GEOMETRY_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/geometry/cad_import_none.cpp)
    message(STATUS "facetray: STEP/IGES import on (OpenCASCADE ${OpenCASCADE_VERSION})")
  else()
    list(REMOVE_ITEM FACETRAY_GEOMETRY_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/geometry/cad_import_occt.cpp)
    message(STATUS "facetray: OpenCASCADE off or not found: STEP/IGES meshes are refused")
  endif()
  add_library(facetray_geometry ${FACETRAY_GEOMETRY_SOURCES})
  target_include_directories(facetray_geometry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                             PRIVATE ${TINYGLTF_INCLUDE_DIR} ${draco_INCLUDE_DIRS})
  target_link_libraries(facetray_geometry
    PUBLIC facetray_runtime Eigen3::Eigen embree
    PRIVATE assimp::assimp tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json draco::draco)
  if(FACETRAY_OCCT)
    # SYSTEM: OpenCASCADE's headers use std::iterator, deprecated in C++17.
    target_include_directories(facetray_geometry SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
    target_link_libraries(facetray_geometry PRIVATE ${FACETRAY_OCCT_LIBS})
  endif()

  # --- samples: the sample spacecraft behind `facetray sample` (docs/sample-spacecraft.md). Only the CLI, tests,
  # bench and Python may link it; nothing in geometry/, solver/, builder/ or the runtime depends on it.
  file(GLOB FACETRAY_SAMPLES_SOURCES CONFIGURE_DEPENDS samples/*.cpp)
  add_library(facetray_samples ${FACETRAY_SAMPLES_SOURCES})
  target_include_directories(facetray_samples PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(facetray_samples PUBLIC facetray_geometry)

  # --- solver: rays, facet physics, per-direction sums, parallel table builder
  file(GLOB FACETRAY_SOLVER_SOURCES CONFIGURE_DEPENDS solver/*.cpp)
  add_library(facetray_solver ${FACETRAY_SOLVER_SOURCES})
  target_include_directories(facetray_solver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(facetray_solver PUBLIC facetray_geometry facetray_runtime TBB::tbb embree)

  # --- builder: table-build orchestration (scheduling, checkpoints, shards and merge, the MPI driver)
  # MPI is optional: without it the shard path still works and `mpirun ... build` is refused clearly.
  option(FACETRAY_WITH_MPI "Build the MPI table builder when MPI is found" ON)
  if(FACETRAY_WITH_MPI)
    find_package(MPI COMPONENTS C)
  endif()
  file(GLOB FACETRAY_BUILDER_SOURCES CONFIGURE_DEPENDS builder/*.cpp)
  if(MPI_C_FOUND)
    list(REMOVE_ITEM FACETRAY_BUILDER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/builder/mpi_none.cpp)
    message(STATUS "facetray: MPI table builds on (${MPI_C_LIBRARIES})")
  else()
    list(REMOVE_ITEM FACETRAY_BUILDER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/builder/mpi_build.cpp)
    message(STATUS "facetray: MPI not found: `mpirun ... facetray build` is refused; --shard and merge work")
  endif()
  add_library(facetray_builder ${FACETRAY_BUILDER_SOURCES})
  target_include_directories(facetray_builder PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(facetray_builder PUBLIC facetray_solver facetray_geometry facetray_runtime TBB::tbb)
  if(MPI_C_FOUND)
    target_link_libraries(facetray_builder PRIVATE MPI::MPI_C)
    # The C API only: mpi.h would otherwise pull in the deprecated C++ bindings, which need their own library.
    target_compile_definitions(facetray_builder PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
  endif()

  # --- the CLI; each cli/cmd_*.cpp registers its own subcommand
  # NetCDF is optional: without it `export --format netcdf` is refused clearly (cli/export_netcdf_none.cpp).
  option(FACETRAY_WITH_NETCDF "Build `export --format netcdf` when libnetcdf (netcdf.h) is found" ON)
  set(FACETRAY_HAS_NETCDF OFF)
  if(FACETRAY_WITH_NETCDF)
    find_path(NETCDF_INCLUDE_DIR netcdf.h)
    find_library(NETCDF_LIBRARY netcdf)
    if(NETCDF_INCLUDE_DIR AND NETCDF_LIBRARY)
      set(FACETRAY_HAS_NETCDF ON)
    endif()
  endif()
  file(GLOB FACETRAY_CLI_SOURCES CONFIGURE_DEPENDS cli/*.cpp)
  if(FACETRAY_HAS_NETCDF)
    list(REMOVE_ITEM FACETRAY_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli/export_netcdf_none.cpp)
    message(STATUS "facetray: NetCDF export on (${NETCDF_LIBRARY})")
  else()
    list(REMOVE_ITEM FACETRAY_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli/export_netcdf.cpp)
    message(STATUS "facetray: NetCDF not found or off: `export --format netcdf` is refused (Debian: libnetcdf-dev)")
  endif()
  add_executable(facetray ${FACETRAY_CLI_SOURCES})
  target_link_libraries(facetray PRIVATE facetray_builder facetray_solver facetray_samples facetray_geometry
                        facetray_dynamics facetray_runtime CLI11::CLI11 nlohmann_json::nlohmann_json
                        tomlplusplus::tomlplusplus PNG::PNG TBB::tbb)
  if(FACETRAY_HAS_NETCDF)
    target_include_directories(facetray PRIVATE ${NETCDF_INCLUDE_DIR})
    target_link_libraries(facetray PRIVATE ${NETCDF_LIBRARY})
  endif()
  set_target_properties(facetray PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()

include(cmake/install.cmake OPTIONAL)

# --- the independent first-hit reference (bench/reference): shares no code with solver/, judges it in tests and
# bench (docs/solver.md, "The independent reference")
if(NOT FACETRAY_RUNTIME_ONLY AND (FACETRAY_BUILD_TESTS OR FACETRAY_BUILD_BENCH))
  add_subdirectory(bench/reference)
endif()

if(FACETRAY_FUZZ AND NOT FACETRAY_RUNTIME_ONLY)
  add_subdirectory(tests/fuzz)
endif()
if(FACETRAY_BUILD_TESTS AND NOT FACETRAY_RUNTIME_ONLY)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FACETRAY_BUILD_BENCH AND NOT FACETRAY_RUNTIME_ONLY AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
if(FACETRAY_BUILD_PYTHON AND NOT FACETRAY_RUNTIME_ONLY AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/python/CMakeLists.txt)
  add_subdirectory(python)
endif()
