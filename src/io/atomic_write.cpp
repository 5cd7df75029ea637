#include "io/atomic_write.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace sheardem::io {
namespace {

[[noreturn]] void fail_errno(const std::string& path, const std::string& what) {
  throw std::runtime_error(fmt::format("{}: {}: {}", path, what, std::strerror(errno)));
}

// fsync a file or directory by name, so the data (or the renames in it) reach the disk.
void fsync_path(const std::string& path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) fail_errno(path, "cannot open for fsync");
  // Some file systems refuse fsync on directories (EINVAL); the rename is still atomic there.
  const bool ok = ::fsync(fd) == 0 || (directory && errno == EINVAL);
  const int saved = errno;
  ::close(fd);
  errno = saved;
  if (!ok) fail_errno(path, "fsync failed");
}

std::string directory_of(const std::string& path) {
  const auto slash = path.rfind('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

bool file_exists(const std::string& path) { return ::access(path.c_str(), F_OK) == 0; }

// Steps 2-4 of the header comment; the temporary file is complete and closed.
void commit(const std::string& tmp, const std::string& path, KeepPrevious keep) {
  fsync_path(tmp, false);
  if (keep == KeepPrevious::yes && file_exists(path) &&
      std::rename(path.c_str(), prev_path(path).c_str()) != 0)
    fail_errno(path, "cannot rename to " + prev_path(path));
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail_errno(tmp, "cannot rename to " + path);
  fsync_path(directory_of(path), true);
}

}  // namespace

std::string tmp_path(const std::string& path) { return path + ".tmp"; }
std::string prev_path(const std::string& path) { return path + ".prev"; }

void write_hdf5_atomically(const std::string& path, const std::function<void(H5File&)>& fill,
                           KeepPrevious keep) {
  const std::string tmp = tmp_path(path);
  try {
    {
      H5File file = H5File::create(tmp);
      fill(file);
      file.flush();
      file.close();
    }  // on a throw the H5File destructor closes the half-written temporary file here
    commit(tmp, path, keep);
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
}

void write_text_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = tmp_path(path);
  try {
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) fail_errno(tmp, "cannot create");
    const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size();
    const int saved = errno;
    if (std::fclose(f) != 0 || !written) {
      if (!written) errno = saved;
      fail_errno(tmp, "writing failed");
    }
    commit(tmp, path, KeepPrevious::no);
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
}

}  // namespace sheardem::io
