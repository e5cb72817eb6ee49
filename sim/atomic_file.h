#pragma once
// Whole-file writes that never leave a half-written file: the bytes go to a temporary file in the same
// directory, are flushed, and the temporary is renamed over the target. Failures throw InputError
// naming the path (a full disk or an unwritable directory is the user's to fix), after removing the
// temporary.

#include <string>
#include <string_view>

namespace eyecatch::sim {

void WriteFileAtomic(const std::string& path, std::string_view bytes);
// Creates the directory (and parents); throws InputError when it cannot.
void EnsureDirectory(const std::string& path);

}  // namespace eyecatch::sim
