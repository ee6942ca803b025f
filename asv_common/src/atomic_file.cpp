#include "asv_common/atomic_file.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <streambuf>
#include <vector>

namespace asv_common {

namespace {

std::string directoryOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

std::string baseNameOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// Temporary files are named "<name>.tmp.<pid>.<random>". A writer killed mid-save (power cut,
// SIGKILL) leaves its temporary behind; it never affects a later save (mkstemp picks a fresh
// name) but would pile up, so each save removes those of <name> whose writer no longer exists.
// A live writer's file (another process saving the same path right now) is never touched.
void removeTemporariesOfDeadWriters(const std::string& path) {
  const std::string prefix = baseNameOf(path) + ".tmp.";
  const std::string dir = directoryOf(path);
  DIR* d = ::opendir(dir.c_str());
  if (!d) return;  // the save itself reports an unusable folder
  std::vector<std::string> stale;
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = name.substr(prefix.size());
    const auto dot = rest.find('.');
    if (dot == 0 || dot == std::string::npos) continue;
    if (rest.find_first_not_of("0123456789") != dot || dot > 9) continue;
    const long pid = std::stol(rest.substr(0, dot));
    if (pid > 0 && pid != static_cast<long>(::getpid()) &&
        ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
      stale.push_back(dir + "/" + name);
    }
  }
  ::closedir(d);
  for (const std::string& f : stale) ::unlink(f.c_str());
}

}  // namespace

namespace {

// An ostream buffer over a file descriptor: 1 MB at a time to write(2), retried on EINTR; the
// first failure's errno is kept and every later write refused.
class FdBuffer : public std::streambuf {
 public:
  explicit FdBuffer(int fd) : fd_(fd), buffer_(1u << 20) {
    setp(buffer_.data(), buffer_.data() + buffer_.size());
  }
  int error() const { return error_; }
  bool flushAll() { return flushBuffer(); }

 protected:
  int_type overflow(int_type c) override {
    if (!flushBuffer()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return flushBuffer() ? 0 : -1; }

 private:
  bool flushBuffer() {
    const char* p = pbase();
    std::size_t left = static_cast<std::size_t>(pptr() - pbase());
    while (left > 0 && error_ == 0) {
      const ssize_t n = ::write(fd_, p, left);
      if (n < 0) {
        if (errno != EINTR) error_ = errno;
        continue;
      }
      p += n;
      left -= static_cast<std::size_t>(n);
    }
    setp(buffer_.data(), buffer_.data() + buffer_.size());
    return error_ == 0;
  }

  int fd_;
  std::vector<char> buffer_;
  int error_ = 0;
};

}  // namespace

void writeFileAtomically(const std::string& path, const std::string& text) {
  writeFileAtomically(path, [&text](std::ostream& os) {
    os.write(text.data(), static_cast<std::streamsize>(text.size()));
  });
}

void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  removeTemporariesOfDeadWriters(path);
  std::string tmpl = path + ".tmp." + std::to_string(::getpid()) + ".XXXXXX";
  std::vector<char> name(tmpl.begin(), tmpl.end());
  name.push_back('\0');
  const int fd = mkstemp(name.data());
  if (fd < 0) {
    throw AtomicWriteError("cannot create a temporary file next to " + path + ": " +
                           std::strerror(errno));
  }
  const std::string tmp(name.data());
  FdBuffer buffer(fd);
  try {
    std::ostream os(&buffer);
    write(os);
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  if (!buffer.flushAll()) {
    const std::string err = std::strerror(buffer.error());
    ::close(fd);
    ::unlink(tmp.c_str());
    throw AtomicWriteError("cannot write " + tmp + ": " + err);
  }
  if (::fchmod(fd, 0644) != 0 || ::fsync(fd) != 0 || ::close(fd) != 0) {
    const std::string err = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw AtomicWriteError("cannot flush " + tmp + ": " + err);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string err = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw AtomicWriteError("cannot rename " + tmp + " to " + path + ": " + err);
  }
  // The rename itself must reach the disk, or a power cut could leave the old name.
  const int dir_fd = ::open(directoryOf(path).c_str(), O_RDONLY | O_DIRECTORY);
  if (dir_fd >= 0) {
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
}

}  // namespace asv_common
