// The harnesses' shared piece: the loaders under test take a path, so an input is written to a
// file of this process first and read back through the real path (io/input_file.h), as
// the tool reads it.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace obsverify::fuzz {

// The input as a file; the same name for every input of this process (it is rewritten).
inline const std::string& WriteInput(const std::uint8_t* data, std::size_t size,
                                     const char* suffix) {
  // The file is the harness's own: it is removed when the process ends.
  static const struct Owned {
    std::string path;
    ~Owned() { std::remove(path.c_str()); }
  } file{"/tmp/obsverify_fuzz_" + std::to_string(::getpid()) + "_" + suffix};
  const std::string& path = file.path;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) __builtin_trap();  // cannot test anything without the file
  if (size > 0 && std::fwrite(data, 1, size, f) != size) __builtin_trap();
  std::fclose(f);
  return path;
}

}  // namespace obsverify::fuzz
