// `motionvocab isomap` end to end: the real binary on CSV and HDF5 inputs, identical bytes
// for --threads 1 and 2, the JSON summary, agreement with a scikit-learn fixture, and the
// documented exit codes with file:line errors.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <Eigen/Dense>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/archive/dataset_matrix.hpp"
#include "io/archive/matrix_csv.hpp"

namespace mv {
namespace {

namespace fs = std::filesystem;

const fs::path kDir = fs::path(MV_TEST_TMP_DIR) / "isomap_command";

// This test's own directory, emptied when it starts: ctest runs the tests in parallel, and
// outputs left by an earlier run must not stand in the way (commands refuse to overwrite).
fs::path test_dir() {
  static const fs::path dir = [] {
    const fs::path d = kDir / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

struct CommandRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

CommandRun run(const std::string& arguments, const std::string& input = "") {
  const fs::path out = test_dir() / "stdout.txt", err = test_dir() / "stderr.txt";
  std::string command = std::string(MV_BINARY) + " " + arguments + " >" + out.string() + " 2>" + err.string();
  if (!input.empty()) {
    const fs::path in = test_dir() / "stdin.txt";
    std::ofstream(in, std::ios::binary) << input;
    command += " <" + in.string();
  }
  const int status = std::system(command.c_str());
  CommandRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

/// The paper's Figure 2 in small: an S traversed along and back four times, offset.
io::RowMatrixXd s_curve_traversals(int samples) {
  io::RowMatrixXd p(4 * samples, 3);
  for (int m = 0; m < 4; ++m) {
    for (int i = 0; i < samples; ++i) {
      const double s = double(m % 2 == 0 ? i : samples - 1 - i) / (samples - 1);
      const double t = 3.0 * std::numbers::pi * (s - 0.5);
      p.row(m * samples + i) << std::sin(t), 0.08 * m, (t > 0 ? 1.0 : -1.0) * (std::cos(t) - 1.0);
    }
  }
  return p;
}

TEST(IsomapCommand, CsvAndHdf5InputsGiveIdenticalBytesForOneAndTwoThreads) {
  const io::RowMatrixXd points = s_curve_traversals(100);
  const std::string csv = (test_dir() / "traversals.csv").string();
  const std::string h5 = (test_dir() / "traversals.h5").string();
  io::write_matrix_csv(csv, points);
  io::write_matrix_dataset(h5, "/points", points);
  const std::string common = " --k 4 --trivial-window 12 --dims 2 --mode st";
  const CommandRun one =
      run("isomap --input " + csv + " --output " + (test_dir() / "one.csv").string() + common + " --threads 1");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const CommandRun two = run("isomap --input " + h5 + ":/points --output " + (test_dir() / "two.csv").string() +
                             common + " --threads 2 --summary");
  ASSERT_EQ(two.exit_code, 0) << two.err;
  const std::string a = slurp(test_dir() / "one.csv"), b = slurp(test_dir() / "two.csv");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  const io::RowMatrixXd embedding = io::read_matrix_csv((test_dir() / "one.csv").string());
  EXPECT_EQ(embedding.rows(), 400);
  EXPECT_EQ(embedding.cols(), 2);

  const nlohmann::json summary = nlohmann::json::parse(two.out);
  EXPECT_EQ(summary["status"], "ok");
  EXPECT_EQ(summary["threads"], 2);
  EXPECT_EQ(summary["points"], 400);
  EXPECT_EQ(summary["wtn_edges"], 399);
  EXPECT_GT(summary["ctn"]["pairs"].get<int>(), 100);
  EXPECT_EQ(summary["graph"]["components"], 1);
  EXPECT_GT(summary["eigensolver"]["matrix_vector_products"].get<int>(), 0);
  EXPECT_EQ(summary["eigenvalues"].size(), 2u);
  EXPECT_EQ(summary["residual_variance"].size(), 2u);
  for (const char* phase : {"read", "neighbors", "geodesics", "eigensolve", "write", "total"}) {
    EXPECT_GE(summary["times_s"][phase].get<double>(), 0.0) << phase;
  }
}

TEST(IsomapCommand, SpatialModeAgreesWithScikitLearn) {
  const std::string fixture = std::string(MV_TEST_DATA_DIR) + "/isomap/s_curve";
  const std::string out = (test_dir() / "s_curve.csv").string();
  const CommandRun r =
      run("isomap --input " + fixture + ".points.csv --output " + out + " --mode spatial --k 10 --dims 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Eigen::MatrixXd ours = io::read_matrix_csv(out);
  const Eigen::MatrixXd reference = io::read_matrix_csv(fixture + ".sklearn.csv");
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(ours.transpose() * reference, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::MatrixXd aligned = ours * svd.matrixU() * svd.matrixV().transpose();
  const double extent = (reference.colwise().maxCoeff() - reference.colwise().minCoeff()).maxCoeff();
  EXPECT_LE((aligned - reference).cwiseAbs().maxCoeff(), 1e-6 * extent);
}

TEST(IsomapCommand, ExitCodesAndMessages) {
  const std::string bad = (test_dir() / "bad.csv").string();
  std::ofstream(bad) << "1,2\n3,4\n5,x\n";
  CommandRun r = run("isomap --input " + bad + " --output " + (test_dir() / "o.csv").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(bad + ":3: column 2: expected a finite number, got 'x'"), std::string::npos) << r.err;

  // Two far clouds: a disconnected graph is rejected input, unless joined.
  io::RowMatrixXd p(40, 2);
  for (int i = 0; i < 40; ++i) p.row(i) << (i < 20 ? 0.0 : 100.0) + std::cos(i), std::sin(i);
  const std::string clouds = (test_dir() / "clouds.csv").string();
  io::write_matrix_csv(clouds, p);
  r = run("isomap --mode spatial --k 3 --input " + clouds + " --output " + (test_dir() / "o.csv").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("2 connected components (sizes 20, 20)"), std::string::npos) << r.err;
  r = run("isomap --mode spatial --k 3 --join-components --input " + clouds + " --output " +
          (test_dir() / "joined.csv").string());
  EXPECT_EQ(r.exit_code, 0) << r.err;

  r = run("isomap --c-atn 0 --input " + clouds + " --output " + (test_dir() / "o.csv").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("c_atn = 0; violated"), std::string::npos) << r.err;
  r = run("isomap --k 3 --epsilon 1 --input " + clouds + " --output " + (test_dir() / "o.csv").string());
  EXPECT_EQ(r.exit_code, 1);
  r = run("isomap --input " + (test_dir() / "missing.h5").string() + ":/points --output " +
          (test_dir() / "o.csv").string());
  EXPECT_EQ(r.exit_code, 2);
  const std::string breaks = (test_dir() / "breaks.csv").string();
  std::ofstream(breaks) << "10\n90\n";  // 90 is past the 40 points
  r = run("isomap --k 3 --breaks " + breaks + " --input " + clouds + " --output " + (test_dir() / "o.csv").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("sequence break 90"), std::string::npos) << r.err;
}

// The embedding goes into the input's own HDF5 file beside what it holds; nothing that
// exists is replaced without --force, and a refused write changes no byte.
TEST(IsomapCommand, WritesIntoAnHdf5FileWithoutLosingWhatItHolds) {
  const io::RowMatrixXd points = s_curve_traversals(30);
  const std::string h5 = (test_dir() / "t.h5").string();
  io::write_matrix_dataset(h5, "/keep", io::RowMatrixXd::Constant(2, 2, 7.0));
  io::write_matrix_dataset(h5, "/X", points);
  const std::string common = " --k 4 --trivial-window 12 --mode st";
  CommandRun r = run("isomap --input " + h5 + ":/X --output " + h5 + ":/emb" + common + " --dims 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(io::read_matrix_dataset(h5, "/keep"), io::RowMatrixXd::Constant(2, 2, 7.0));
  EXPECT_EQ(io::read_matrix_dataset(h5, "/X"), points);
  const io::RowMatrixXd embedding = io::read_matrix_dataset(h5, "/emb");
  EXPECT_EQ(embedding.rows(), points.rows());

  const std::string before = slurp(h5);
  r = run("isomap --input " + h5 + ":/X --output " + h5 + ":/emb" + common + " --dims 3");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(h5 + ":/emb: exists; not replaced (--force replaces it)"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(h5), before);

  r = run("isomap --input " + h5 + ":/X --output " + h5 + ":/emb" + common + " --dims 3 --force");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(io::read_matrix_dataset(h5, "/emb").cols(), 3);
  EXPECT_EQ(io::read_matrix_dataset(h5, "/keep"), io::RowMatrixXd::Constant(2, 2, 7.0));
  EXPECT_EQ(io::read_matrix_dataset(h5, "/X"), points);
  EXPECT_FALSE(fs::exists(h5 + ".partial"));

  // A CSV that exists, and a file that is not HDF5, are refused just the same.
  const std::string csv = (test_dir() / "mine.csv").string(), text = (test_dir() / "notes.h5").string();
  std::ofstream(csv) << "my notes\n";
  std::ofstream(text) << "not hdf5\n";
  r = run("isomap --input " + h5 + ":/X --output " + csv + common);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(slurp(csv), "my notes\n");
  r = run("isomap --input " + h5 + ":/X --output " + text + ":/emb" + common + " --force");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("not an HDF5 file"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(text), "not hdf5\n");
}

// "-" reads standard input and writes standard output: the same numbers as through files.
TEST(IsomapCommand, DashIsStandardInputAndOutput) {
  const io::RowMatrixXd points = s_curve_traversals(30);
  const std::string csv = (test_dir() / "points.csv").string(), out = (test_dir() / "out.csv").string();
  io::write_matrix_csv(csv, points);
  const std::string common = " --k 4 --trivial-window 12 --dims 2 --mode st";
  ASSERT_EQ(run("isomap --input " + csv + " --output " + out + common).exit_code, 0);
  const CommandRun piped = run("isomap --input - --output -" + common, slurp(csv));
  ASSERT_EQ(piped.exit_code, 0) << piped.err;
  EXPECT_EQ(piped.out, slurp(out));
  EXPECT_FALSE(fs::exists(test_dir() / "-"));
  const CommandRun both = run("isomap --input " + csv + " --output - --summary" + common);
  EXPECT_EQ(both.exit_code, 1);
  const CommandRun config = run("config --check -", "synth: {frames: 0}\n");
  EXPECT_EQ(config.exit_code, 1);
  EXPECT_NE(config.err.find("key synth.frames"), std::string::npos) << config.err;
  EXPECT_EQ(run("config --check -", "synth: {frames: 10}\n").exit_code, 0);
}

}  // namespace
}  // namespace mv
