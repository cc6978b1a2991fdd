#include "mujoco_load.hpp"

#include <algorithm>
#include <memory>
#include <mutex>

namespace gdcbf::envs {

mjModel* load_mjcf(std::string_view xml, const std::string& file, std::string& error) {
  static std::mutex compile_mutex;
  const std::lock_guard lock(compile_mutex);
  auto vfs = std::make_unique<mjVFS>();  // about 2 MB: not on the stack
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), file.c_str(), int(xml.size())) != 0) {
    error = "cannot make a virtual file";
    return nullptr;
  }
  std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs->filedata[mj_findFileVFS(vfs.get(), file.c_str())]));
  char message[1000] = "";
  mjModel* m = mj_loadXML(file.c_str(), vfs.get(), message, sizeof message);
  mj_deleteVFS(vfs.get());
  if (!m) error = message;
  return m;
}

}  // namespace gdcbf::envs
