// The HDF5 geodesic store: rows written in blocks of any size read back as any rectangle,
// and block-wise geodesics through it equal the in-memory matrix float for float.

#include "io/archive/geodesic_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <array>
#include <random>
#include <vector>

#include "engine/manifold/blockwise_geodesics.hpp"
#include "engine/manifold/st_isomap.hpp"
#include "io/archive/archive_error.hpp"

namespace mv {
namespace {

std::string scratch(const std::string& name) {
  std::filesystem::create_directories(MV_TEST_TMP_DIR);
  return std::string(MV_TEST_TMP_DIR) + "/" + name;
}

TEST(Hdf5GeodesicStore, RowsInBlocksReadBackAsAnyRectangle) {
  const Eigen::Index n = 301;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0, 100);
  GeodesicMatrix m(n, n);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = u(rng);
  const std::string path = scratch("store.h5");
  {
    io::Hdf5GeodesicStore store(path, n, 64);
    EXPECT_EQ(store.points(), n);
    for (Eigen::Index begin = 0, size = 1; begin < n; begin += size, size = size * 2 + 1) {
      const Eigen::Index count = std::min(size, n - begin);
      store.write_rows(begin, m.middleRows(begin, count));
    }
    for (auto [r0, c0, rows, cols] :
         std::vector<std::array<Eigen::Index, 4>>{{0, 0, n, n}, {5, 200, 70, 101}, {300, 0, 1, n}, {0, 64, 64, 64}}) {
      GeodesicMatrix out(rows, cols);
      store.read_block(r0, c0, out);
      EXPECT_TRUE(out == m.block(r0, c0, rows, cols)) << r0 << " " << c0;
    }
    GeodesicMatrix outside(2, 2);
    EXPECT_THROW(store.read_block(n - 1, 0, outside), io::ArchiveError);
  }
  EXPECT_FALSE(std::filesystem::exists(path));  // scratch: removed with the store
}

TEST(Hdf5GeodesicStore, BlockwiseGeodesicsThroughTheFileEqualTheInMemoryMatrix) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0, 1);
  PointMatrix points(400, 3);
  for (Eigen::Index i = 0; i < points.size(); ++i) points.data()[i] = g(rng);
  StIsomapOptions o;
  o.mode = EmbeddingMode::spatial;
  o.join_components = true;
  StIsomapResult step1;
  const NeighborhoodGraph graph = st_isomap_graph(points, {}, o, step1);
  const GeodesicResult exact = geodesic_distances(graph);
  const std::string path = scratch("blockwise.h5");
  io::Hdf5GeodesicStore store(path, graph.vertex_count(), 256, true);
  ASSERT_EQ(blockwise_geodesic_distances(graph, store).status, GeodesicStatus::ok);
  GeodesicMatrix back(graph.vertex_count(), graph.vertex_count());
  store.read_block(0, 0, back);
  EXPECT_EQ((back.array() != exact.distances.array()).count(), 0);
}

}  // namespace
}  // namespace mv
