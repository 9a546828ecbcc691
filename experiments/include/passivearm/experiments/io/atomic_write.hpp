// Files appear whole or not at all: written to a temporary in the same folder, then renamed.
// The temporary's name is unpredictable (`<path>.tmp.<pid>.<random>`) and it is created
// exclusively (O_CREAT | O_EXCL), so a link planted in the output folder is never followed;
// temporaries of killed runs are removed by the next write of the same file. A process reads
// a folder's entries once, at its first write there: a temporary left by a process killed
// after that is removed by the next process that writes its file.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace passivearm::experiments {

// A fresh temporary name for `path` (not created).
std::string TemporaryPathFor(const std::string& path);

// Removes `<path>.tmp.<pid>.*` entries whose process no longer runs (left by a killed run);
// links among them are removed, never followed. Errors are ignored (best effort).
void RemoveStaleTemporaries(const std::string& path);

// Throws InvalidInput("output", ...) if `path` exists and !overwrite.
void RequireNewOrOverwrite(const std::string& path, bool overwrite);

// Makes `path`'s folder if it is missing and checks, by creating and removing an exclusive
// temporary there, that a file can be written in it; throws InvalidInput("output", ...) with the
// system's reason (a read-only folder, no permission) otherwise. Called before the work whose
// result goes there, so that nothing is computed for nothing.
void RequireWritableFolderFor(const std::string& path);

// The whole of a regular file of at most `max_bytes` (a config, a map, a CSV recording);
// throws InvalidInput(field, ...) naming the file for anything else (missing, a directory, a
// device, too large), before reading it.
std::string ReadTextFile(const std::string& path, const std::string& field, std::size_t max_bytes);
inline constexpr std::size_t kMaxConfigBytes = std::size_t{16} << 20;  // YAML: 16 MiB
inline constexpr std::size_t kMaxCsvBytes = std::size_t{4} << 30;      // a CSV: 4 GiB

// Writes `text` to `path` through an exclusive temporary, after removing `path`'s temporaries
// of processes that no longer run (as RemoveStaleTemporaries, from the folder's listing taken
// at this process's first write there); throws RequireNewOrOverwrite's error or IoError naming
// the file (the temporary removed, `path` untouched).
void WriteFileAtomically(const std::string& path, std::string_view text, bool overwrite);

}  // namespace passivearm::experiments
