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

}  // namespace pivotal
