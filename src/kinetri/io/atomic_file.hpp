// Atomic file output: the content goes to FILE.tmp, is flushed to disk (fsync), then
// renamed over FILE, so a reader never sees a half-written file and a crash leaves
// either the old or the new version.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace kinetri::io {

/// Writes `content` to `file` atomically. Creates missing parent directories. Returns an
/// empty string on success, else a message naming the file and the failing step.
[[nodiscard]] std::string atomic_write(const std::filesystem::path& file, std::string_view content);

}  // namespace kinetri::io
