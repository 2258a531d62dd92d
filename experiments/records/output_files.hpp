#pragma once
// Result files are written atomically (temporary file in the same folder, then rename), so an
// interrupted or failed command never leaves a partial or corrupted file behind.
#include <string>

namespace cti {

void write_file_atomic(const std::string& path, const std::string& content);
// Creates a folder (and its parents) or throws naming it.
void ensure_directory(const std::string& path);

}  // namespace cti
