#include "blendem/io/snapshot.hpp"

#include <cstring>
#include <fstream>

#include "blendem/core/atomic_file.hpp"
#include "blendem/core/input_error.hpp"

namespace blendem {
namespace {
template <class T>
void put(std::ostream& out, const T& v) {
  out.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T>
void put_array(std::ostream& out, const std::vector<T>& v) {
  out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
}
template <class T>
void get(std::istream& in, T& v, const std::string& path) {
  if (!in.read(reinterpret_cast<char*>(&v), sizeof(T))) throw InputError(path + ": truncated snapshot");
}
template <class T>
void get_array(std::istream& in, std::vector<T>& v, std::size_t n, const std::string& path) {
  v.resize(n);
  if (!in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T))))
    throw InputError(path + ": truncated snapshot");
}
}  // namespace

void write_snapshot(const std::string& path, const State& state) {
  const ParticleStore& p = state.particles;
  const std::size_t n = p.size();
  std::vector<std::uint32_t> slot(n);  // index of each id
  for (std::size_t i = 0; i < n; ++i) slot[p.id[i]] = static_cast<std::uint32_t>(i);
  auto by_id = [&](const auto& values) {
    std::vector<std::decay_t<decltype(values[0])>> out(n);
    for (std::size_t k = 0; k < n; ++k) out[k] = values[slot[k]];
    return out;
  };
  bool typed = false;  // several types: version 2, else version 1 as before
  for (std::uint16_t t : p.type) typed |= t != 0;
  write_file_atomically(
      path,
      [&](std::ostream& out) {
        out.write(kSnapshotMagic, 8);
        put(out, typed ? kSnapshotVersion : std::uint32_t{1});
        put(out, std::uint32_t{0});
        put(out, static_cast<std::uint64_t>(n));
        put(out, state.time);
        put(out, state.step);
        put_array(out, by_id(p.id));
        put_array(out, by_id(p.position));
        put_array(out, by_id(p.velocity));
        put_array(out, by_id(p.angular_velocity));
        put_array(out, by_id(p.radius));
        if (typed) put_array(out, by_id(p.type));
      },
      true);
}

Snapshot read_snapshot(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the snapshot");
  char magic[8];
  if (!in.read(magic, 8) || std::memcmp(magic, kSnapshotMagic, 8) != 0)
    throw InputError(path + ": not a blendem snapshot");
  std::uint32_t version = 0, reserved = 0;
  std::uint64_t n = 0;
  Snapshot s;
  get(in, version, path);
  if (version != 1 && version != kSnapshotVersion)
    throw InputError(path + ": snapshot version " + std::to_string(version) + ", this blendem reads versions 1 to " +
                     std::to_string(kSnapshotVersion));
  get(in, reserved, path);
  get(in, n, path);
  // The arrays take 84 bytes a particle (86 in version 2) after the 40-byte
  // header; a count that the file cannot hold is refused before anything is allocated.
  const std::streamoff here = in.tellg();
  in.seekg(0, std::ios::end);
  const std::streamoff end = in.tellg();
  in.seekg(here);
  const std::uint64_t per_bead = version == 1 ? 84 : 86;
  if (n != static_cast<std::uint64_t>(end - 40) / per_bead || static_cast<std::uint64_t>(end - 40) % per_bead != 0)
    throw InputError(path + ": truncated or corrupt snapshot (its size does not match its particle count)");
  get(in, s.time, path);
  get(in, s.step, path);
  get_array(in, s.id, n, path);
  get_array(in, s.position, n, path);
  get_array(in, s.velocity, n, path);
  get_array(in, s.angular_velocity, n, path);
  get_array(in, s.radius, n, path);
  if (version == 1)
    s.type.assign(n, 0);
  else
    get_array(in, s.type, n, path);
  return s;
}

}  // namespace blendem
