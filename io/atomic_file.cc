// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "io/atomic_file.h"

#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

namespace ikopt {

Expected<bool> WriteFileAtomically(const std::string& path, const std::string& content) {
  if (path.empty()) return Expected<bool>::Error("output path is empty");
  std::string pattern = path + ".tmp-XXXXXX";
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int fd = mkstemp(name.data());
  if (fd < 0) {
    return Expected<bool>::Error(
        path + ": cannot create a temporary file next to it: " + std::strerror(errno));
  }
  const std::string tmp(name.data());
  auto fail = [&](const std::string& what) {
    const std::string reason = std::strerror(errno);
    ::unlink(tmp.c_str());
    return Expected<bool>::Error(path + ": " + what + ": " + reason);
  };
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      ::close(fd);
      return fail("write failed");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 && errno != EINVAL && errno != EROFS) {
    ::close(fd);
    return fail("flush failed");
  }
  if (::close(fd) != 0) return fail("close failed");
  // mkstemp creates the file with mode 0600; give it the usual permissions (0666 & ~umask).
  const mode_t mask = ::umask(0);
  ::umask(mask);
  if (::chmod(tmp.c_str(), 0666 & ~mask) != 0) return fail("chmod failed");
  if (std::rename(tmp.c_str(), path.c_str()) != 0) return fail("rename failed");
  return true;
}

}  // namespace ikopt
