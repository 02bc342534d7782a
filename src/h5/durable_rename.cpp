#include "durable_rename.hpp"

#include <cerrno>

#include <fcntl.h>
#include <unistd.h>

namespace durable {
namespace {

// fsync of a path opened read-only (a directory too, with O_DIRECTORY): 0 or the errno of open/fsync.
int sync_path(const std::filesystem::path& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_RDONLY | O_CLOEXEC);
  if (fd < 0) return errno;
  int error = 0;
  while (::fsync(fd) != 0) {
    if (errno == EINTR) continue;
    error = errno == EINVAL || errno == EROFS ? 0 : errno;  // a file system without fsync: nothing to flush
    break;
  }
  ::close(fd);
  return error;
}

}  // namespace

void sync_and_rename(const std::filesystem::path& from, const std::filesystem::path& to, std::error_code& ec) {
  ec.clear();
  if (const int error = sync_path(from, 0); error != 0) {
    ec = std::error_code(error, std::generic_category());
    return;
  }
  std::filesystem::rename(from, to, ec);
  if (ec) return;
  const std::filesystem::path dir = to.has_parent_path() ? to.parent_path() : std::filesystem::path(".");
  (void)sync_path(dir, O_DIRECTORY);
}

}  // namespace durable
