// A file the tool writes is replaced in one step or not at all (docs/cli.md §6.2, "Output"):
// the contents go to a fresh temporary file in the target's own directory (mkstemp, so no other
// file is ever opened, truncated or removed), are flushed, and the temporary file is renamed
// over the target, which is atomic within one file system. A symbolic link is followed to the
// file it names and that file is replaced; the link itself stays a link. A failure removes the
// temporary file and leaves the target as it was.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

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

}  // namespace obsverify
