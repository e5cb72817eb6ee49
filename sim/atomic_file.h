#pragma once
// Whole-file writes that never leave a half-written file: the bytes go to a temporary file in the same
// directory, are flushed, and the temporary is renamed over the target. Failures throw InputError
// naming the path (a full disk or an unwritable directory is the user's to fix), after removing the
// temporary.

#include <string>
#include <string_view>

namespace eyecatch::sim {

void WriteFileAtomic(const std::string& path, std::string_view bytes);

// The same, written piece by piece (a file too large to hold whole): Append the pieces, then Commit
// renames the temporary into place. Destroyed without Commit, it removes the temporary.
class AtomicFileWriter {
 public:
  explicit AtomicFileWriter(std::string path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  void Append(std::string_view bytes);
  void Commit();

 private:
  void Fail(const char* what, int err);  // removes the temporary and throws InputError

  std::string path_, tmp_;
  int fd_ = -1;
};
// Creates the directory (and parents); throws InputError when it cannot.
void EnsureDirectory(const std::string& path);

}  // namespace eyecatch::sim
