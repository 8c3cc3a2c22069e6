// An output file written while it grows (log.csv, can.log): its memory is a 1 MiB buffer, not the
// run's length. It goes to PATH.part and is renamed to PATH by commit(), so a file named PATH is
// always whole; without commit() (an exception) the part file is removed.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

namespace walkex::harness {

class StreamedFile {
 public:
  /// Throws std::runtime_error naming the path when it cannot be created.
  explicit StreamedFile(std::string path);
  ~StreamedFile();
  StreamedFile(const StreamedFile&) = delete;
  StreamedFile& operator=(const StreamedFile&) = delete;

  /// Append here, then call written(): one buffer, no copy per line.
  std::string& buffer() { return buffer_; }
  /// Writes the buffer out once it holds 1 MiB.
  void written() {
    if (buffer_.size() >= kFlushBytes) flush();
  }
  void write(std::string_view text) {
    buffer_.append(text);
    written();
  }
  /// Everything written, the file closed and renamed to its path. Throws naming it on an error.
  void commit();
  const std::string& path() const { return path_; }

 private:
  static constexpr size_t kFlushBytes = size_t{1} << 20;
  void flush();

  std::string path_, part_;
  std::FILE* file_ = nullptr;
  std::string buffer_;
  bool failed_ = false;
};

}  // namespace walkex::harness
