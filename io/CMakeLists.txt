# io/: everything that touches bytes. May include engine/, never jobs/.
mv_add_room(mv_io_motion io/motion mv_engine_skeleton TBB::tbb)
mv_add_room(mv_io_archive io/archive mv_io_motion mv_engine hdf5::hdf5 OpenSSL::Crypto)

add_library(mv_io INTERFACE)
target_link_libraries(mv_io INTERFACE mv_io_motion mv_io_archive)
