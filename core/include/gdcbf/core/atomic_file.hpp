// Writing a file so that a crash, a kill or a full disk never leaves half of it in place: the content
// goes to a temporary file beside it, is flushed to the disk, and only then renamed over the old one
// (rename within a directory is atomic on POSIX file systems). Every layer that writes results uses it.
#pragma once

#include "gdcbf/core/input_error.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

namespace gdcbf {

// The temporary that write_file_atomically uses for `path`; a process killed while writing leaves it
// behind, so whoever owns the directory may remove stale ones (remove_stale_temporaries).
inline std::string temporary_path_of(const std::string& path) { return path + ".tmp." + std::to_string(::getpid()); }

// Flushes a written file's data to the disk (the rename that follows must not reach the disk before the
// data does, or a power cut leaves an empty file under the final name). Returns errno, 0 on success.
inline int sync_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return errno;
  const int status = ::fsync(fd) == 0 ? 0 : errno;
  ::close(fd);
  return status;
}

// Makes a rename in `directory` durable; errors are ignored (some file systems refuse to sync a
// directory, and the rename itself has already succeeded).
inline void sync_directory(const std::filesystem::path& directory) {
  const int fd = ::open(directory.empty() ? "." : directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

// Moves a fully written temporary over `path`, durably; on failure removes it and throws.
inline void commit_temporary(const std::string& temporary, const std::string& path) {
  if (const int error = sync_file(temporary); error != 0) {
    std::remove(temporary.c_str());
    throw InputError(path, "", std::string("cannot write: ") + std::strerror(error));
  }
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
  if (ec) {
    std::remove(temporary.c_str());
    throw InputError(path, "", "cannot rename the temporary file into place: " + ec.message());
  }
  sync_directory(std::filesystem::path(path).parent_path());
}

inline void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  const std::string temporary = temporary_path_of(path);
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path, "", std::string("cannot write: ") + std::strerror(errno));
    // The write that fails (a full disk) sets errno; the stream only remembers that something failed.
    errno = 0;
    try {
      write(out);
    } catch (...) {
      out.close();
      std::remove(temporary.c_str());
      throw;
    }
    if (out) out.flush();
    if (!out) {
      const int error = errno;
      out.close();
      std::remove(temporary.c_str());
      throw InputError(path, "", std::string("cannot write: ") + (error != 0 ? std::strerror(error) : "write failed"));
    }
  }
  commit_temporary(temporary, path);
}

// Removes the temporaries that killed writers left in `directory` for the given file names.
inline void remove_stale_temporaries(const std::filesystem::path& directory, std::initializer_list<std::string> names) {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(directory, ec)) {
    const std::string file = entry.path().filename().string();
    for (const auto& name : names)
      if (file.starts_with(name + ".tmp.")) std::filesystem::remove(entry.path(), ec);
  }
}

}  // namespace gdcbf
