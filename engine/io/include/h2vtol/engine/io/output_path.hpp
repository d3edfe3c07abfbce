#pragma once
// Output safety for every file h2vtol writes (results, optimize, simulate, as-built studies): a
// run takes a lock next to its target ("<path>.lock", created exclusively, holding its pid) so
// that two runs never write one file; it writes a temporary ("<path>.partial", created
// exclusively under the lock), checks every close, flushes it to disk and only then renames it
// onto the target; the target is only ever a regular file.
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace h2vtol {

// The environment refused the output: disk full, permission, a name too long, an I/O error. The
// message names the path and the reason. Exit code 6 (h2vtol's main).
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Checks an output path before any computation. InputError: it exists and `force` is false
// ("use --force"), it exists and is not a regular file (a folder, a device, a symbolic link:
// never replaced, --force or not), or its folder does not exist. OutputError: the folder is not
// writable, or the name is longer than the file system allows.
void check_output_path(const std::string& path, bool force);

// The lock of one output: acquired in the constructor ("<path>.lock" created with O_EXCL; a lock
// whose process no longer exists is taken over), released in the destructor. Throws InputError
// "another run (pid N) is writing PATH" when a live run holds it, OutputError when the lock
// cannot be created.
class OutputLock {
 public:
  explicit OutputLock(std::string path);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  std::string lock_path_;
};

// The temporary of `path`, "<path>.partial".
std::string partial_path(const std::string& path);

// Flushes `temp` to disk (fsync), renames it onto `path` and flushes the folder. Throws
// OutputError naming the path and the reason; on any failure `temp` is removed and `path` is
// left as it was.
void durable_rename(const std::string& temp, const std::string& path);

// Flushes a file to disk (fsync). Throws OutputError naming the path and the reason.
void flush_to_disk(const std::string& path);

// Writes a text file (h2vtol size --as-built) the same way: lock, exclusive temporary, checked
// write and close, durable rename.
void write_text_file(const std::string& path, const std::string& text);

// A folder of text files written whole (h2vtol report: index.html and summary.md), with the same
// guarantees: check_output_folder before any work, then write_text_folder.
// InputError: `dir` exists and `force` is false; it exists and is not a folder holding only
// regular files named in `names` (a folder h2vtol wrote: any other is never replaced, --force or
// not: a file, a link, a folder with other files); its parent folder does not exist. OutputError:
// the parent is not writable, or the name is too long for it.
void check_output_folder(const std::string& dir, const std::vector<std::string>& names, bool force);
// Writes `files` (name, text) as the folder `dir`: under the lock "<dir>.lock", into the folder
// "<dir>.partial" (a stale one holding only such files is removed first), each file created
// exclusively, written, flushed to disk and closed, then the folder flushed and renamed onto
// `dir`. An existing `dir` (a folder of only those names) is swapped with it in one step
// (renameat2 RENAME_EXCHANGE; where the file system lacks it, moved aside first) and removed.
// OutputError naming the path and the reason on any failure; the temporary is then removed and
// `dir` is left as it was.
void write_text_folder(const std::string& dir, const std::vector<std::pair<std::string, std::string>>& files);

// An OutputError for `what` on `path` with errno's reason when errno is set.
OutputError output_error(const std::string& path, const std::string& what);

}  // namespace h2vtol
