// File helpers shared by the two halves of the output-folder code (output_folder.cpp: locks and
// units; folder_claim.cpp: opening a folder and its marker). Private to cli/.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace armtune::cli::detail {

// The hidden bookkeeping folder of a unit (output_folder.hpp).
inline constexpr const char* kMeta = ".armtune";

// dir/.armtune/name.
std::string meta(const std::string& dir, const std::string& name);
// The file's bytes ("" when it cannot be read).
std::string read_all(const std::string& path);
// The file's non-empty lines (none when it cannot be read).
std::vector<std::string> read_lines(const std::string& path);
// A file written through path.tmp.<pid>: write() appends, commit() syncs, closes and renames it
// into place; not committed, the temporary is removed when the object ends. Both throw
// std::runtime_error "cannot write <path>: <reason>" (the temporary then goes with the object).
class DurableFile {
 public:
  explicit DurableFile(std::string path);
  DurableFile(DurableFile&& o) noexcept;
  DurableFile& operator=(DurableFile&&) = delete;
  DurableFile(const DurableFile&) = delete;
  ~DurableFile();
  void write(const char* data, std::size_t size);
  // Asks the kernel to start writing what write() has handed it so far to the disk, without
  // waiting (Linux sync_file_range). A file written over a long command calls it after each
  // piece, so commit()'s fsync has only the last piece left to wait for. A file system that
  // cannot start an early writeback leaves it all to commit().
  void start_writeback();
  void commit();
  const std::string& path() const { return path_; }

 private:
  [[noreturn]] void fail(int err) const;
  std::string path_, tmp_;
  int fd_ = -1;
  long long written_ = 0, handed_ = 0;  // bytes written / bytes whose writeback has started
};

// Writes path through path.tmp.<pid> and a rename, with fsync (a DurableFile written at once).
void write_durable(const std::string& path, const std::string& content);

}  // namespace armtune::cli::detail
