#pragma once
// Result files are written atomically (temporary file in the same folder, then rename), so an
// interrupted or failed command never leaves a partial or corrupted file behind.
#include <iosfwd>
#include <string>

namespace cti {

// The path that names the standard output: `--json -`.
constexpr const char* kStandardOutput = "-";

// Writes `content` to `path` atomically; `path` "-" writes it to `standard_output` (std::cout
// when null) instead. Throws std::runtime_error naming the file when it cannot be written.
void write_file_atomic(const std::string& path, const std::string& content, std::ostream* standard_output = nullptr);
// Removes from `dir` (not below it) the temporary files write_file_atomic leaves when its process
// is killed between writing and renaming (".NAME.tmp.PID"). Only for a folder no other process
// is writing (one its caller holds a lock on). A missing folder is fine; nothing else is removed.
void remove_stale_temporaries(const std::string& dir);
// Creates a folder (and its parents) or throws naming it.
void ensure_directory(const std::string& path);

}  // namespace cti
