// File helpers shared by every command: whole-file reads with a user-facing error,
// and atomic writes (write a temporary beside the target, then rename), so that a
// file is written completely or not at all.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace pivotal {

/// Reads a whole file; a missing or unreadable file is an InputError naming it.
std::string read_text_file(const std::filesystem::path& path);

/// Writes `content` to `path` atomically. Throws OutputError (output_set.h) naming `path`
/// on I/O failure (the temporary is removed; the target is untouched).
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

/// A file written as it is computed (margins.csv of a long log), for a path in an output
/// set's staging directory (output_set.h), which makes the set's files appear at once.
/// Text is buffered and written in 1 MiB pieces; close() flushes and fsyncs. Throws
/// OutputError naming `path` on I/O failure. Destroyed unclosed, the file is removed.
class StreamedFile {
 public:
  explicit StreamedFile(std::filesystem::path path);
  ~StreamedFile();
  StreamedFile(const StreamedFile&) = delete;
  StreamedFile& operator=(const StreamedFile&) = delete;
  /// The buffer to append to; write it out with flush_if_full() now and then.
  std::string& buffer() { return buf_; }
  void flush_if_full();
  void close();

 private:
  void write_out();
  std::filesystem::path path_;
  std::FILE* f_ = nullptr;
  std::string buf_;
};

}  // namespace pivotal
