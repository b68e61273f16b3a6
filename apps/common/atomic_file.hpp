#pragma once
#include <optional>
#include <string>

namespace marmot::cli {

/// Writes `text` to `path` through a temporary file in the same folder and a rename, so a reader
/// never sees half a file and a failure leaves any previous file untouched. UsageError when `path`
/// is a directory, std::runtime_error naming the file otherwise.
void writeFileAtomically(const std::string& path, const std::string& text);

/// Why `path` cannot be written by writeFileAtomically (its folder is missing, or the name is taken
/// by a directory, FIFO, socket or device, which a rename would replace), or nothing. Callers that
/// check before long work throw their own error with it.
std::optional<std::string> outputTargetProblem(const std::string& path);

}  // namespace marmot::cli
