#include "pivotal/models/io.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "pivotal/models/check_macros.h"
#include "pivotal/models/error.h"
#include "pivotal/models/output_set.h"

namespace pivotal {

std::string read_text_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path.string(), 0, 0, "is a directory (expected a file)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), 0, 0, std::string("cannot be opened: ") + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path.string(), 0, 0, "read failed");
  return std::move(ss).str();
}

void write_file_atomic(const std::filesystem::path& path, std::string_view content) {
  std::string tmp_name(1, '.');
  tmp_name += path.filename().string();
  tmp_name += ".tmp.";
  tmp_name += std::to_string(static_cast<long>(::getpid()));
  const auto tmp = path.parent_path() / tmp_name;
  {
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw OutputError(path, std::strerror(errno));
    const bool ok = std::fwrite(content.data(), 1, content.size(), f) == content.size();
    const bool flushed = std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
    const bool closed = std::fclose(f) == 0;
    if (!ok || !flushed || !closed) {
      const std::string why = std::strerror(errno);
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw OutputError(path, why);
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::error_code rm;
    std::filesystem::remove(tmp, rm);
    throw OutputError(path, ec.message());
  }
}

namespace {
constexpr std::size_t kStreamedFilePiece = 1 << 20;
}

StreamedFile::StreamedFile(std::filesystem::path path) : path_(std::move(path)) {
  f_ = std::fopen(path_.c_str(), "wb");
  if (!f_) throw OutputError(path_, std::strerror(errno));
  buf_.reserve(2 * kStreamedFilePiece);
}

StreamedFile::~StreamedFile() {
  if (!f_) return;
  std::fclose(f_);
  std::error_code ec;
  std::filesystem::remove(path_, ec);
}

void StreamedFile::write_out() {
  PIVOTAL_DEMAND(f_ != nullptr);
  if (std::fwrite(buf_.data(), 1, buf_.size(), f_) != buf_.size()) throw OutputError(path_, std::strerror(errno));
  buf_.clear();
}

void StreamedFile::flush_if_full() {
  if (buf_.size() >= kStreamedFilePiece) write_out();
}

void StreamedFile::close() {
  write_out();
  const bool flushed = std::fflush(f_) == 0 && ::fsync(::fileno(f_)) == 0;
  const std::string why = std::strerror(errno);
  const bool closed = std::fclose(f_) == 0;
  f_ = nullptr;
  if (!flushed || !closed) {
    std::error_code ec;
    std::filesystem::remove(path_, ec);
    throw OutputError(path_, why);
  }
}

}  // namespace pivotal
