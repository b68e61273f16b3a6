#pragma once
#include <string>

namespace marmot::cli {

/// Writes `text` to `path` through a temporary file in the same folder and a rename, so a reader
/// never sees half a file and a failure leaves any previous file untouched. UsageError when `path`
/// is a directory, std::runtime_error naming the file otherwise.
void writeFileAtomically(const std::string& path, const std::string& text);

}  // namespace marmot::cli
