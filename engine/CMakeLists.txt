# engine/: pure computation. No files, no HDF5, no YAML, no logging sinks.
mv_add_room(mv_engine_skeleton engine/skeleton Eigen3::Eigen TBB::tbb)
mv_add_room(mv_engine_manifold engine/manifold Eigen3::Eigen Spectra::Spectra TBB::tbb)

add_library(mv_engine INTERFACE)
target_link_libraries(mv_engine INTERFACE mv_engine_skeleton mv_engine_manifold)
