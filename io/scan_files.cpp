#include "io/scan_files.hpp"

#include "io/error.hpp"
#include "io/point_cloud_io.hpp"

#include <algorithm>
#include <filesystem>
#include <system_error>

namespace georeg::io {

namespace {

namespace fs = std::filesystem;

/// The point-cloud files of one folder, sorted by name; other files (README, times.txt) are skipped.
std::vector<std::string> scans_in_folder(const std::string& folder) {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    if (!e.is_regular_file()) continue;
    try {
      format_from_extension(e.path().string());
      files.push_back(e.path().string());
    } catch (const InputError&) {
    }
  }
  if (ec) throw InputError(folder, "", "cannot list the folder: " + ec.message());
  if (files.empty()) {
    throw InputError(folder, "", "no point-cloud files (.pcd .ply .bin .3d .xyz .txt .csv .las) in this folder");
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

std::vector<std::string> list_scan_files(const std::vector<std::string>& files_or_folders) {
  std::vector<std::string> files;
  for (const std::string& a : files_or_folders) {
    std::error_code ec;
    if (fs::is_directory(a, ec)) {
      const std::vector<std::string> in_folder = scans_in_folder(a);
      files.insert(files.end(), in_folder.begin(), in_folder.end());
      continue;
    }
    if (!fs::is_regular_file(a, ec)) throw InputError(a, "", "no such scan file or folder");
    format_from_extension(a);  // unknown extension / LAZ: the reader's own message
    files.push_back(a);
  }
  return files;
}

}  // namespace georeg::io
