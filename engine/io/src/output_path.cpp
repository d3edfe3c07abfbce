#include "h2vtol/engine/io/output_path.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>
#include <algorithm>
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

// Whether `dir` is a folder whose entries are all regular files named in `names`.
bool holds_only(const std::string& dir, const std::vector<std::string>& names) {
  std::error_code ec;
  std::filesystem::directory_iterator it(dir, ec);
  if (ec) return false;
  for (const std::filesystem::directory_entry& e : it) {
    const std::string name = e.path().filename().string();
    if (std::find(names.begin(), names.end(), name) == names.end()) return false;
    const std::filesystem::file_status st = std::filesystem::symlink_status(e.path(), ec);
    if (ec || !std::filesystem::is_regular_file(st)) return false;
  }
  return true;
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

// Writes `text` to the new file `path` and flushes it to disk; false with errno set on failure
// (the file may be left; the caller removes its folder).
bool write_synced(const std::string& path, const std::string& text) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return false;
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = EIO;
      const int saved = errno;
      ::close(fd);
      errno = saved;
      return false;
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int saved = errno;
    ::close(fd);
    errno = saved;
    return false;
  }
  return ::close(fd) == 0;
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

void check_output_folder(const std::string& dir, const std::vector<std::string>& names, bool force) {
  if (dir.empty()) throw InputError("the output folder is empty");
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::symlink_status(dir, ec);
  if (std::filesystem::exists(st)) {
    if (!std::filesystem::is_directory(st)) {
      throw InputError(dir + ": exists and is not a folder (a file, a device, a link); not replaced, "
                             "--force or not");
    }
    if (!holds_only(dir, names)) {
      throw InputError(dir + ": exists and holds other files than a report's (" + joined(names) +
                       "); h2vtol only ever replaces a folder it wrote, --force or not");
    }
    if (!force) throw InputError(dir + ": exists; use --force to replace it or --out for another folder");
  }
  std::string trimmed = dir;
  while (trimmed.size() > 1 && trimmed.back() == '/') trimmed.pop_back();
  const std::string folder = folder_of(trimmed);
  if (!std::filesystem::is_directory(folder, ec)) {
    throw InputError(dir + ": the folder " + folder + " does not exist");
  }
  const std::string name = std::filesystem::path(trimmed).filename().string();
  const long name_max = ::pathconf(folder.c_str(), _PC_NAME_MAX);
  if (name_max > 0 && name.size() + 8 > static_cast<size_t>(name_max)) {
    errno = ENAMETOOLONG;
    throw output_error(dir, "the folder name is too long for its parent");
  }
  errno = 0;
  if (::access(folder.c_str(), W_OK | X_OK) != 0) {
    throw output_error(dir, "the folder " + folder + " is not writable");
  }
}

void write_text_folder(const std::string& dir_in, const std::vector<std::pair<std::string, std::string>>& files) {
  std::string dir = dir_in;
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  std::vector<std::string> names;
  for (const auto& f : files) names.push_back(f.first);
  const OutputLock lock(dir);
  const std::string temp = partial_path(dir);
  std::error_code ec;
  if (std::filesystem::exists(std::filesystem::symlink_status(temp, ec))) {
    // Left by a writer that was killed (we hold the lock): removed when it is one of ours.
    if (!std::filesystem::is_directory(std::filesystem::symlink_status(temp, ec)) || !holds_only(temp, names)) {
      throw InputError(temp + ": exists and is not a report's temporary folder; remove it");
    }
    std::filesystem::remove_all(temp, ec);
  }
  errno = 0;
  if (::mkdir(temp.c_str(), 0755) != 0) throw output_error(dir, "cannot create the folder " + temp);
  auto fail = [&](const std::string& what) {
    const OutputError e = output_error(dir, what);
    std::error_code ignored;
    std::filesystem::remove_all(temp, ignored);
    return e;
  };
  for (const auto& [name, text] : files) {
    errno = 0;
    if (!write_synced(temp + "/" + name, text)) throw fail("cannot write " + temp + "/" + name);
  }
  errno = 0;
  if (!sync_path(temp, O_RDONLY | O_DIRECTORY)) throw fail("cannot flush " + temp + " to disk");
  struct stat st {};
  if (::lstat(dir.c_str(), &st) == 0) {
    if (!S_ISDIR(st.st_mode) || !holds_only(dir, names)) {
      std::filesystem::remove_all(temp, ec);
      throw InputError(dir + ": exists and is not a report folder h2vtol wrote; not replaced");
    }
    errno = 0;
    if (::renameat2(AT_FDCWD, temp.c_str(), AT_FDCWD, dir.c_str(), RENAME_EXCHANGE) == 0) {
      std::filesystem::remove_all(temp, ec);  // the old report, now at the temporary's name
    } else {
      // No RENAME_EXCHANGE here (EINVAL, ENOSYS): the old folder aside, the new one in.
      const std::string old = dir + ".old";
      if (std::filesystem::exists(std::filesystem::symlink_status(old, ec))) {
        if (!holds_only(old, names)) throw fail(old + " exists and is not a report folder; remove it");
        std::filesystem::remove_all(old, ec);
      }
      errno = 0;
      if (::rename(dir.c_str(), old.c_str()) != 0) throw fail("cannot move the old report aside");
      errno = 0;
      if (::rename(temp.c_str(), dir.c_str()) != 0) {
        const OutputError e = fail("cannot move the finished report into place");
        ::rename(old.c_str(), dir.c_str());
        throw e;
      }
      std::filesystem::remove_all(old, ec);
    }
  } else {
    errno = 0;
    if (::rename(temp.c_str(), dir.c_str()) != 0) throw fail("cannot move the finished report into place");
  }
  sync_path(folder_of(dir), O_RDONLY | O_DIRECTORY);  // the rename itself; best effort
}

// Whether process `pid` runs: it exists (kill 0; EPERM: another user's) and is not a zombie
// (killed, its parent not yet reaping it: under mpirun, or in a container whose first process
// reaps nothing, a killed run stays a zombie and its lock would never be taken over).
namespace {
bool process_alive(pid_t pid) {
  if (!(::kill(pid, 0) == 0 || errno == EPERM)) return false;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return true;  // no /proc: alive as far as kill says
  const size_t paren = line.rfind(')');       // "pid (comm) S ...": comm may hold spaces
  return paren == std::string::npos || paren + 2 >= line.size() || line[paren + 2] != 'Z';
}
}  // namespace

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
    if (holder > 0 && holder <= INT_MAX && process_alive(static_cast<pid_t>(holder))) {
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
