#include "streamed_file.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace walkex::harness {

StreamedFile::StreamedFile(std::string path) : path_(std::move(path)), part_(path_ + ".part") {
  file_ = std::fopen(part_.c_str(), "wb");
  if (!file_)
    throw std::runtime_error(path_ + ": cannot be written (" + std::strerror(errno) + ")");
  buffer_.reserve(kFlushBytes + (kFlushBytes >> 4));
}

StreamedFile::~StreamedFile() {
  if (!file_) return;  // committed
  std::fclose(file_);
  std::error_code ec;
  std::filesystem::remove(part_, ec);
}

void StreamedFile::flush() {
  if (!buffer_.empty() && std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size())
    failed_ = true;
  buffer_.clear();
}

void StreamedFile::commit() {
  flush();
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  std::error_code ec;
  if (failed_ || !closed) {
    std::filesystem::remove(part_, ec);
    throw std::runtime_error(path_ + ": write failed (disk full?)");
  }
  std::filesystem::rename(part_, path_, ec);
  if (ec) throw std::runtime_error(path_ + ": cannot be renamed into place (" + ec.message() + ")");
}

}  // namespace walkex::harness
