#include "io/motion/motion_file.hpp"

#include <cctype>
#include <cstdlib>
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

std::int64_t probe_frame_count(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return 0;
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  std::int64_t frames = 0;
  for (std::string line; std::getline(in, line);) {
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos) continue;
    if (ext == ".bvh") {
      if (line.compare(first, 7, "Frames:") == 0) return std::strtoll(line.c_str() + first + 7, nullptr, 10);
    } else if (ext == ".amc") {
      const std::size_t last = line.find_last_not_of(" \t\r");
      bool digits = true;
      for (std::size_t i = first; i <= last; ++i) digits = digits && std::isdigit(static_cast<unsigned char>(line[i]));
      frames += digits ? 1 : 0;
    } else {
      return 0;
    }
  }
  return frames;
}

}  // namespace mv::io
