#pragma once
// The version of cti and the git commit it was built from, recorded in every result file.

namespace cti {

const char* cti_version();     // "0.2.0"
const char* cti_git_commit();  // 12 hex digits, "+dirty" when built from modified files, or "unknown"

}  // namespace cti
