// Every file the tool reads (study files, the claims file, rig logs) is opened here, so one
// rule holds for all of them: only a regular file of bounded size is read. A FIFO would block
// the open (and the read) for ever, and /dev/zero or /dev/urandom never end; a huge file would
// be read until the allocation fails. Each is refused before a byte is read, with one line
// "<path>: <why>" (docs/study_format.md, docs/rig_log_format.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace obsverify {

// Largest rig log read: about 2.5 h at 500 Hz with a few extra columns (~100 MB an hour).
inline constexpr std::uint64_t kMaxRigLogBytes = std::uint64_t{256} << 20;  // 256 MiB
// Largest study or claims file (TOML); data/claims.toml is ~70 kB.
inline constexpr std::uint64_t kMaxTomlFileBytes = std::uint64_t{4} << 20;  // 4 MiB

// An input file refused or unreadable; what() is "<path>: <why>".
class InputFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An open regular file of at most max_bytes. The open uses O_NONBLOCK, so a FIFO or device
// does not block before fstat can refuse it; the size is checked before anything is read.
class InputFile {
 public:
  InputFile(const std::string& path, std::uint64_t max_bytes);  // throws InputFileError
  ~InputFile();
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  int fd() const { return fd_; }
  std::size_t size() const { return size_; }
  // The whole file; a file that grew past max_bytes since the open is refused.
  std::string ReadAll() const;

 private:
  std::string path_;
  std::uint64_t max_bytes_;
  int fd_ = -1;
  std::size_t size_ = 0;
};

// InputFile(path, max_bytes).ReadAll().
std::string ReadInputFile(const std::string& path, std::uint64_t max_bytes);

}  // namespace obsverify
