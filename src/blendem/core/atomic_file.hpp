#pragma once
// Writing a file so that a reader never sees it half written: write beside it,
// flush to disk, rename over it. A failure leaves the old file as it was.
#include <functional>
#include <ostream>
#include <string>

namespace blendem {

// Calls write(stream) for a temporary file next to `path`, then renames it to
// `path`. Throws std::runtime_error naming the file on any failure.
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write,
                           bool binary = false);

}  // namespace blendem
