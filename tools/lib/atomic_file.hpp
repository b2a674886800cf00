// Writing a file so that a crash, a kill or a power cut at any moment leaves either the old file
// or the new one, never a truncated or mixed one: the text goes to a temporary file beside the
// target, which is flushed to the disk (fsync) and renamed over the target (rename(2) is atomic
// on POSIX file systems), then the directory is synced so the rename itself is durable.
#pragma once
#include <string>

namespace jtf::tools {

// Returns "" on success, else why it failed (the target then is untouched; the temporary file
// is removed).
std::string write_file_atomically(const std::string& path, const std::string& text);

}  // namespace jtf::tools
