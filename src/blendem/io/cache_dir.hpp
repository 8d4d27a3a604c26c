#pragma once
#include <cstdlib>
#include <string>

namespace blendem {

// Where blendem keeps what it can rebuild (settled benchmark beds, baked SDFs):
// $BLENDEM_CACHE, else ~/.cache/blendem.
inline std::string default_cache_dir() {
  if (const char* c = std::getenv("BLENDEM_CACHE"); c && *c) return c;
  if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.cache/blendem";
  return ".blendem-cache";
}

}  // namespace blendem
