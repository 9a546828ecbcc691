// Files appear whole or not at all: written to a temporary in the same folder, then renamed.
// The temporary's name is unpredictable (`<path>.tmp.<pid>.<random>`) and it is created
// exclusively (O_CREAT | O_EXCL), so a link planted in the output folder is never followed;
// temporaries of killed runs are removed by the next write of the same file.
#pragma once

#include <string>

namespace passivearm::experiments {

// A fresh temporary name for `path` (not created).
std::string TemporaryPathFor(const std::string& path);

// Removes `<path>.tmp.<pid>.*` entries whose process no longer runs (left by a killed run);
// links among them are removed, never followed. Errors are ignored (best effort).
void RemoveStaleTemporaries(const std::string& path);

// Throws InvalidInput("output", ...) if `path` exists and !overwrite.
void RequireNewOrOverwrite(const std::string& path, bool overwrite);

// Writes `text` to `path` through an exclusive temporary; throws RequireNewOrOverwrite's error
// or IoError naming the file (the temporary removed, `path` untouched).
void WriteFileAtomically(const std::string& path, const std::string& text, bool overwrite);

}  // namespace passivearm::experiments
