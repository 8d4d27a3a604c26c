#pragma once
#include <stdexcept>
#include <string>

namespace blendem {

// A problem with user input. what() is one line: "FILE:LINE: KEY: problem".
// The command line turns it into exit code 2.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace blendem
