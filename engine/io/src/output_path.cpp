#include "h2vtol/engine/io/output_path.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "h2vtol/models/error.hpp"

namespace h2vtol {
namespace {

std::string folder_of(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

// fsync of a path opened read-only (a file or a folder); false with errno set on failure.
bool sync_path(const std::string& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  const int saved = errno;
  ::close(fd);
  errno = saved;
  return ok;
}

}  // namespace

OutputError output_error(const std::string& path, const std::string& what) {
  const int e = errno;
  return OutputError(path + ": " + what + (e != 0 ? std::string(" (") + std::strerror(e) + ")" : ""));
}

void check_output_path(const std::string& path, bool force) {
  if (path.empty()) throw InputError("the output path is empty");
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::symlink_status(path, ec);
  if (std::filesystem::exists(st)) {
    if (!std::filesystem::is_regular_file(st)) {
      throw InputError(path + ": exists and is not a regular file (a folder, a device, a link); "
                              "h2vtol only ever replaces a regular file");
    }
    if (!force) throw InputError(path + ": exists; use --force to overwrite or --out for another file");
  }
  const std::string folder = folder_of(path);
  if (!std::filesystem::is_directory(folder, ec)) {
    throw InputError(path + ": the folder " + folder + " does not exist");
  }
  const std::string name = std::filesystem::path(path).filename().string();
  const long name_max = ::pathconf(folder.c_str(), _PC_NAME_MAX);
  // The temporary and the lock add ".partial" / ".lock" to the name.
  if (name_max > 0 && name.size() + 8 > static_cast<size_t>(name_max)) {
    errno = ENAMETOOLONG;
    throw output_error(path, "the file name is too long for its folder");
  }
  errno = 0;
  if (::access(folder.c_str(), W_OK | X_OK) != 0) {
    throw output_error(path, "the folder " + folder + " is not writable");
  }
}

std::string partial_path(const std::string& path) { return path + ".partial"; }

OutputLock::OutputLock(std::string path) : lock_path_(std::move(path) + ".lock") {
  for (int attempt = 0; attempt < 2; ++attempt) {
    errno = 0;
    const int fd = ::open(lock_path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd >= 0) {
      const std::string pid = std::to_string(::getpid()) + "\n";
      const bool ok = ::write(fd, pid.data(), pid.size()) == static_cast<ssize_t>(pid.size());
      ::close(fd);
      if (!ok) {
        ::unlink(lock_path_.c_str());
        throw output_error(lock_path_, "cannot write the lock");
      }
      return;
    }
    if (errno != EEXIST) throw output_error(lock_path_, "cannot create the lock");
    // Held: by a live run, or left by one that was killed.
    long holder = 0;
    std::ifstream(lock_path_) >> holder;
    if (holder > 0 && holder <= INT_MAX &&
        (::kill(static_cast<pid_t>(holder), 0) == 0 || errno == EPERM)) {
      const std::string target = lock_path_.substr(0, lock_path_.size() - 5);
      throw InputError("another run (pid " + std::to_string(holder) + ") is writing " + target +
                       "; wait for it, or remove " + lock_path_ + " if no such run exists");
    }
    ::unlink(lock_path_.c_str());  // stale: its process is gone
  }
  throw output_error(lock_path_, "cannot take over a stale lock");
}

OutputLock::~OutputLock() { ::unlink(lock_path_.c_str()); }

void durable_rename(const std::string& temp, const std::string& path) {
  errno = 0;
  if (!sync_path(temp, O_RDONLY)) {
    const OutputError e = output_error(path, "cannot flush " + temp + " to disk");
    ::unlink(temp.c_str());
    throw e;
  }
  // The target may only be a regular file (checked before the run; checked again here).
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    ::unlink(temp.c_str());
    throw InputError(path + ": exists and is not a regular file; not replaced");
  }
  errno = 0;
  if (::rename(temp.c_str(), path.c_str()) != 0) {
    const OutputError e = output_error(path, "cannot move the finished file into place");
    ::unlink(temp.c_str());
    throw e;
  }
  sync_path(folder_of(path), O_RDONLY | O_DIRECTORY);  // the rename itself; best effort
}

void flush_to_disk(const std::string& path) {
  errno = 0;
  if (!sync_path(path, O_RDONLY)) throw output_error(path, "cannot flush it to disk");
}

void write_text_file(const std::string& path, const std::string& text) {
  const OutputLock lock(path);
  const std::string temp = partial_path(path);
  ::unlink(temp.c_str());  // a stale one (we hold the lock)
  errno = 0;
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw output_error(path, "cannot create " + temp);
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const OutputError e = output_error(path, "cannot write " + temp);
      ::close(fd);
      ::unlink(temp.c_str());
      throw e;
    }
    done += static_cast<size_t>(n);
  }
  if (::close(fd) != 0) {
    const OutputError e = output_error(path, "cannot close " + temp);
    ::unlink(temp.c_str());
    throw e;
  }
  durable_rename(temp, path);
}

}  // namespace h2vtol
