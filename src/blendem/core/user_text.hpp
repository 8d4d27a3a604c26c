#pragma once
// The user's own text inside our messages, and the names that become paths.
#include <cstddef>
#include <string>
#include <string_view>

namespace blendem {

// A message quotes at most this many characters of what the user wrote: a
// 50 MB value must not become a 50 MB error line.
inline constexpr std::size_t kQuotedCharacters = 80;

// `text` as a message shows it: its first kQuotedCharacters characters (code
// points), control bytes and bytes that are not UTF-8 as \xNN, and "… (N
// characters in all)" when it was cut.
std::string shortened(std::string_view text);
// The same inside single quotes.
std::string in_quotes(std::string_view text);

// A run's name becomes a folder (out/NAME) and part of file names, so it is a
// plain file name: 1 to kMaxRunNameLength characters of A-Z a-z 0-9 . _ - +,
// not starting with '.' or '-'.
inline constexpr std::size_t kMaxRunNameLength = 100;
// Why `name` cannot name a run, or "" when it can.
std::string run_name_problem(std::string_view name);

}  // namespace blendem
