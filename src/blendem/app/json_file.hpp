#pragma once
// A command's JSON figures (`bench --json FILE`) written out.
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "blendem/app/commands.hpp"

namespace blendem {

// Writes `j` to `file`: kExitOk, or one line and kExitFailure when it cannot.
inline int write_json_file(const std::string& file, const nlohmann::json& j) {
  std::ofstream f(file);
  f << j.dump(2) << "\n";
  if (!f) {
    std::fprintf(stderr, "blendem: error: %s: cannot write\n", file.c_str());
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace blendem
