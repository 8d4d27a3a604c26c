#pragma once
// One owner per run (or study) folder: an exclusive flock(2) on FOLDER/.lock,
// held until the process ends. The kernel drops it when the process dies, so a
// SIGKILL leaves no stale lock; the file stays and holds the last owner's pid.
#include <string>

namespace blendem {

inline constexpr const char* kLockFileName = ".lock";

// Locks `dir` (which exists) for this process, creating its lock file.
// Throws InputError naming the process that holds it.
void lock_folder(const std::string& dir);
// The same for a folder that may hold a lock file already but must not be
// written to yet: locks it when the lock file exists, does nothing when it
// does not (no process holds a folder without one). Throws as lock_folder.
void lock_folder_if_locked(const std::string& dir);

}  // namespace blendem
