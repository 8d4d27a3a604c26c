#include "blendem/io/labels_file.hpp"

#include <cstring>
#include <fstream>

#include "blendem/core/atomic_file.hpp"
#include "blendem/core/input_error.hpp"

namespace blendem {
namespace {
constexpr char kMagic[8] = {'B', 'L', 'N', 'D', 'L', 'A', 'B', 'L'};
constexpr std::uint32_t kVersion = 1;
}  // namespace

void write_labels(const std::string& path, const BedLabels& labels) {
  write_file_atomically(
      path,
      [&](std::ostream& out) {
        out.write(kMagic, sizeof kMagic);
        out.write(reinterpret_cast<const char*>(&kVersion), sizeof kVersion);
        const std::uint64_t n = labels.bits.size();
        out.write(reinterpret_cast<const char*>(&n), sizeof n);
        out.write(reinterpret_cast<const char*>(labels.median), sizeof labels.median);
        out.write(reinterpret_cast<const char*>(labels.bits.data()), static_cast<std::streamsize>(n));
      },
      true);
}

BedLabels read_labels(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the labels file");
  char magic[8];
  std::uint32_t version = 0;
  std::uint64_t n = 0;
  BedLabels l;
  in.read(magic, sizeof magic);
  if (!in || std::memcmp(magic, kMagic, sizeof kMagic) != 0) throw InputError(path + ": not a blendem labels file");
  in.read(reinterpret_cast<char*>(&version), sizeof version);
  if (!in || version != kVersion) throw InputError(path + ": labels format version " + std::to_string(version));
  in.read(reinterpret_cast<char*>(&n), sizeof n);
  in.read(reinterpret_cast<char*>(l.median), sizeof l.median);
  if (!in) throw InputError(path + ": truncated labels file");
  // The count must match the file's size before anything is allocated for it.
  const auto body = in.tellg();
  in.seekg(0, std::ios::end);
  const auto size = static_cast<std::uint64_t>(in.tellg());
  in.seekg(body);
  if (size != static_cast<std::uint64_t>(body) + n)
    throw InputError(path + ": truncated or padded labels file (" + std::to_string(n) + " beads declared)");
  l.bits.resize(n);
  in.read(reinterpret_cast<char*>(l.bits.data()), static_cast<std::streamsize>(n));
  if (!in) throw InputError(path + ": truncated labels file");
  return l;
}

}  // namespace blendem
