// A file the tool writes is replaced in one step or not at all (docs/cli.md §2, "Output"):
// the contents go to a fresh temporary file in the target's own directory (mkstemp, so no other
// file is ever opened, truncated or removed), are flushed, and the temporary file is renamed
// over the target, which is atomic within one file system. A symbolic link is followed to the
// file it names and that file is replaced; the link itself stays a link. A replaced file keeps
// its permission bits. A failure, or a signal that ends the program, removes the temporary file
// and leaves the target as it was.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

#include "io/signal_cleanup.h"

namespace obsverify {

// A file could not be written; what() is one line naming the file and the reason.
class FileWriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The file a write to `path` replaces: `path`, or the end of its chain of symbolic links.
// Throws FileWriteError for an empty path, a loop of links, or an existing target that is not a
// regular file (a directory, a FIFO, a device).
std::string WriteTarget(const std::string& path);

// Writes `contents` to WriteTarget(path) through a temporary sibling and a rename. A new file
// gets the mode an ordinary new file would have (0666 & ~umask); a replaced file keeps its own.
// Throws FileWriteError.
void WriteFileAtomically(const std::string& path, std::string_view contents);

// The same, streamed: contents are appended as they are produced (buffered, never all held in
// memory) and the file replaces its target only at Commit(). The temporary name is
// ".NAME.XXXXXX", with NAME shortened when that would exceed the directory's name limit.
class AtomicFile {
 public:
  // Creates the temporary file beside WriteTarget(path); throws FileWriteError.
  explicit AtomicFile(const std::string& path);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  // Removes the temporary file unless Commit() renamed it.
  ~AtomicFile();

  // Throws FileWriteError at the first failed write, naming the file and the reason.
  void Write(std::string_view bytes);
  // Flushes, syncs and renames the temporary file over the target; throws FileWriteError.
  void Commit();
  // Bytes written so far.
  unsigned long long size() const { return size_; }
  const std::string& temp_path() const { return temp_; }

 private:
  void Flush();
  [[noreturn]] void Fail(const std::string& why);

  std::string path_, target_, temp_, buffer_;
  std::unique_ptr<RemoveOnSignal> on_signal_;
  int fd_ = -1;
  unsigned long long size_ = 0;
  bool committed_ = false;
};

}  // namespace obsverify
