# The classic first-hit pixel array (SPAD / pyRTX), written apart from solver/ so that a solver bug cannot hide in
# both: it links the geometry (mesh reading) and Embree, never facetray_solver.
add_library(facetray_reference STATIC first_hit_array.cpp)
target_include_directories(facetray_reference PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(facetray_reference PUBLIC facetray_geometry embree TBB::tbb Eigen3::Eigen)
