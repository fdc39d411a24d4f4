#include "outputs/run_folder_marker.h"

#include <fstream>
#include <string>
#include <system_error>

namespace railcosim::outputs {

bool has_run_folder_marker(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(std::filesystem::symlink_status(dir / kRunFolderMarker, ec))) return false;
  std::ifstream in(dir / kRunFolderMarker, std::ios::binary);
  std::string first;
  std::getline(in, first);
  return first.rfind("railcosim run folder", 0) == 0;
}

}  // namespace railcosim::outputs
