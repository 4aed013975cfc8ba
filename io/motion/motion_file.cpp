#include "io/motion/motion_file.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/motion/asf_amc.hpp"
#include "io/motion/bvh.hpp"

namespace mv::io {

namespace fs = std::filesystem;

std::string read_file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(path, 0, "cannot open file for reading");
  std::string bytes;
  in.seekg(0, std::ios::end);
  const auto size = in.tellg();
  if (size < 0) throw ParseError(path, 0, "cannot determine file size");
  bytes.resize(static_cast<std::size_t>(size));
  in.seekg(0, std::ios::beg);
  in.read(bytes.data(), size);
  if (!in) throw ParseError(path, 0, "read failed");
  return bytes;
}

namespace {

std::string find_asf_beside(const std::string& amc_path) {
  const fs::path dir = fs::path(amc_path).parent_path();
  std::vector<fs::path> candidates;
  for (const auto& entry : fs::directory_iterator(dir.empty() ? fs::path(".") : dir)) {
    if (entry.is_regular_file() && entry.path().extension() == ".asf") candidates.push_back(entry.path());
  }
  if (candidates.size() != 1) {
    throw ParseError(amc_path, 0,
                     "an AMC file needs its ASF skeleton: expected exactly one .asf beside it, found " +
                         std::to_string(candidates.size()) + " (pass --asf)");
  }
  return candidates.front().string();
}

}  // namespace

Motion read_motion_file(const std::string& path, const std::string& asf_path, double amc_fps) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".bvh") return read_bvh(path);
  if (ext == ".amc") {
    const Skeleton skeleton = read_asf(asf_path.empty() ? find_asf_beside(path) : asf_path);
    return read_amc(path, skeleton, amc_fps);
  }
  throw ParseError(path, 0, "unknown file type '" + ext + "'; expected .bvh or .amc");
}

}  // namespace mv::io
