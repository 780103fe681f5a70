#include "io/input_file.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace obsverify {
namespace {

std::string Kind(mode_t m) {
  if (S_ISDIR(m)) return "a directory";
  if (S_ISFIFO(m)) return "a FIFO";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}

std::string Mib(std::uint64_t bytes) {
  return fmt::format("{:g} MiB", static_cast<double>(bytes) / (1 << 20));
}

}  // namespace

InputFile::InputFile(const std::string& path, std::uint64_t max_bytes)
    : path_(path), max_bytes_(max_bytes) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd_ < 0) throw InputFileError(fmt::format("{}: cannot open: {}", path, std::strerror(errno)));
  struct stat st {};
  std::string why;
  if (::fstat(fd_, &st) != 0) {
    why = fmt::format("cannot read: {}", std::strerror(errno));
  } else if (!S_ISREG(st.st_mode)) {
    why = "cannot read: " + Kind(st.st_mode) + ", not a regular file";
  } else if (static_cast<std::uint64_t>(st.st_size) > max_bytes) {
    why =
        fmt::format("the file has {} bytes, more than the limit of {}", st.st_size, Mib(max_bytes));
  }
  if (!why.empty()) {
    ::close(fd_);
    fd_ = -1;
    throw InputFileError(path + ": " + why);
  }
  size_ = static_cast<std::size_t>(st.st_size);
  // A regular file never blocks; blocking reads are the plain case for the readers below.
  ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) & ~O_NONBLOCK);
}

InputFile::~InputFile() {
  if (fd_ >= 0) ::close(fd_);
}

std::string InputFile::ReadAll() const {
  std::string out(size_, '\0');
  std::size_t have = 0;
  while (true) {
    if (have == out.size()) {
      // The file may have grown since fstat: one byte more than allowed is enough to refuse.
      if (out.size() >= max_bytes_ + 1) break;
      out.resize(std::min<std::uint64_t>(max_bytes_ + 1, out.size() + (std::size_t{1} << 16)));
    }
    const ssize_t n = ::read(fd_, out.data() + have, out.size() - have);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputFileError(fmt::format("{}: cannot read: {}", path_, std::strerror(errno)));
    }
    if (n == 0) break;
    have += static_cast<std::size_t>(n);
  }
  if (have > max_bytes_)
    throw InputFileError(
        fmt::format("{}: the file grew past the limit of {} while read", path_, Mib(max_bytes_)));
  out.resize(have);
  return out;
}

std::string ReadInputFile(const std::string& path, std::uint64_t max_bytes) {
  return InputFile(path, max_bytes).ReadAll();
}

}  // namespace obsverify
