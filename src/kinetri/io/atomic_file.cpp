#include "kinetri/io/atomic_file.hpp"

#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <unistd.h>

namespace kinetri::io {

std::string atomic_write(const std::filesystem::path& file, std::string_view content) {
  namespace fs = std::filesystem;
  auto sys = [&](const std::string& what, const fs::path& p) {
    return p.string() + ": " + what + ": " + std::strerror(errno);
  };
  const fs::path parent = file.has_parent_path() ? file.parent_path() : fs::path(".");
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) return parent.string() + ": cannot create directory: " + ec.message();
  const fs::path tmp = fs::path(file.string() + ".tmp");
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return sys("cannot create", tmp);
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      std::string msg = sys("write failed", tmp);
      ::close(fd);
      ::unlink(tmp.c_str());
      return msg;
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    std::string msg = sys("fsync failed", tmp);
    ::close(fd);
    ::unlink(tmp.c_str());
    return msg;
  }
  if (::close(fd) != 0) {
    std::string msg = sys("close failed", tmp);
    ::unlink(tmp.c_str());
    return msg;
  }
  if (::rename(tmp.c_str(), file.c_str()) != 0) {
    std::string msg = sys("cannot rename into place", file);
    ::unlink(tmp.c_str());
    return msg;
  }
  // Make the rename itself durable; failure here does not lose data, so it is not fatal.
  const int dfd = ::open(parent.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
  return {};
}

}  // namespace kinetri::io
