# engine/: pure computation. No files, no HDF5, no YAML, no logging sinks.
mv_add_room(mv_engine_numeric engine/numeric)
mv_add_room(mv_engine_parallel engine/parallel TBB::tbb)
mv_add_room(mv_engine_skeleton engine/skeleton mv_engine_parallel Eigen3::Eigen)
mv_add_room(mv_engine_segment engine/segment mv_engine_skeleton mv_engine_parallel)
mv_add_room(mv_engine_manifold engine/manifold mv_engine_numeric mv_engine_parallel Eigen3::Eigen Spectra::Spectra)
mv_add_room(mv_engine_cluster engine/cluster mv_engine_numeric Eigen3::Eigen)
mv_add_room(mv_engine_eval engine/eval Eigen3::Eigen)
mv_add_room(mv_engine_vocab engine/vocab mv_engine_manifold mv_engine_cluster mv_engine_eval mv_engine_parallel)
mv_add_room(mv_engine_synth engine/synth mv_engine_vocab mv_engine_segment mv_engine_skeleton)
mv_add_room(mv_engine_generator engine/generator mv_engine_skeleton mv_engine_parallel)

add_library(mv_engine INTERFACE)
target_link_libraries(mv_engine INTERFACE mv_engine_numeric mv_engine_parallel mv_engine_skeleton mv_engine_segment mv_engine_manifold
  mv_engine_cluster mv_engine_eval mv_engine_vocab mv_engine_synth mv_engine_generator)

# Unity builds (MV_UNITY_BUILD, on by default): SingleSourcePaths' state holds types of
# the file's anonymous namespace, which only its own translation unit may do.
set_source_files_properties(manifold/geodesics.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
