// libFuzzer target: any bytes as a case file must give a Case or an
// InputError, never a crash, a hang or another exception.
#include <cstddef>
#include <cstdint>
#include <string>

#include "blendem/core/input_error.hpp"
#include "blendem/io/case_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    blendem::load_case_text(text, "fuzz.toml");
  } catch (const blendem::InputError&) {
  }
  return 0;
}
