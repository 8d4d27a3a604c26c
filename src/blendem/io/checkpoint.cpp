#include "blendem/io/checkpoint.hpp"

#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "blendem/core/version.hpp"
#include "blendem/core/atomic_file.hpp"
#include "blendem/core/input_error.hpp"
#include "blendem/core/user_text.hpp"

namespace blendem {
namespace {

constexpr char kMagic[8] = {'B', 'L', 'N', 'D', 'C', 'K', 'P', 'T'};

class Writer {
 public:
  template <class T>
  void put(const T& v) {
    const char* p = reinterpret_cast<const char*>(&v);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  template <class T>
  void put_array(const std::vector<T>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    const char* p = reinterpret_cast<const char*>(v.data());
    bytes_.insert(bytes_.end(), p, p + v.size() * sizeof(T));
  }
  const std::vector<char>& bytes() const { return bytes_; }

 private:
  std::vector<char> bytes_;
};

class Reader {
 public:
  Reader(const std::vector<char>& bytes, std::string path) : bytes_(bytes), path_(std::move(path)) {}
  template <class T>
  void get(T& v) {
    need(sizeof(T));
    std::memcpy(&v, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
  }
  template <class T>
  void get_array(std::vector<T>& v, std::uint64_t expected = UINT64_MAX) {
    std::uint64_t n = 0;
    get(n);
    if (expected != UINT64_MAX && n != expected) throw InputError(path_ + ": corrupt checkpoint (array sizes disagree)");
    if (n > (bytes_.size() - at_) / sizeof(T)) throw InputError(path_ + ": truncated checkpoint");
    v.resize(n);
    if (n > 0) std::memcpy(v.data(), bytes_.data() + at_, n * sizeof(T));  // data() may be null when empty
    at_ += n * sizeof(T);
  }
  bool done() const { return at_ == bytes_.size(); }

 private:
  void need(std::size_t n) const {
    if (bytes_.size() - at_ < n) throw InputError(path_ + ": truncated checkpoint");
  }
  const std::vector<char>& bytes_;
  std::string path_;
  std::size_t at_ = 0;
};

std::string padded_version() {
  std::string v(kVersion);
  v.resize(16, '\0');
  return v;
}

}  // namespace

std::uint64_t content_hash(const void* data, std::size_t size, std::uint64_t seed) {
  const auto* p = static_cast<const unsigned char*>(data);
  std::uint64_t h = seed;
  for (std::size_t i = 0; i < size; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ull;
  }
  return h;
}

std::uint64_t file_content_hash(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open");
  std::stringstream s;
  s << in.rdbuf();
  const std::string text = s.str();
  return content_hash(text.data(), text.size());
}

namespace {

// The record's bytes: the name's length and bytes, then the numbers.
std::vector<char> record_bytes(const FolderRecord& r) {
  Writer w;
  w.put_array(std::vector<char>(r.case_name.begin(), r.case_name.end()));
  for (const RowsDigest* d : {&r.series, &r.mixing, &r.surface}) {
    w.put(d->lines);
    w.put(d->hash);
  }
  w.put(r.labels);
  w.put(r.snapshots);
  return w.bytes();
}

FolderRecord record_from(const std::vector<char>& bytes, const std::string& path) {
  Reader r(bytes, path);
  FolderRecord f;
  std::vector<char> name;
  r.get_array(name);
  f.case_name.assign(name.begin(), name.end());
  const auto get_digest = [&](RowsDigest& d) {
    r.get(d.lines);
    r.get(d.hash);
  };
  get_digest(f.series);
  get_digest(f.mixing);
  get_digest(f.surface);
  r.get(f.labels);
  r.get(f.snapshots);
  if (!r.done()) throw InputError(path + ": corrupt checkpoint (folder record)");
  return f;
}

// A record is a name and a few numbers; more is damage.
constexpr std::uint64_t kMaxRecordBytes = 4096;

}  // namespace

void write_checkpoint(const std::string& path, const State& state, std::uint64_t case_hash,
                      const FolderRecord& record) {
  const ParticleStore& p = state.particles;
  Writer w;
  w.put(state.time);
  w.put(state.step);
  w.put(state.rebuilds);
  w.put_array(p.id);
  w.put_array(p.type);
  w.put_array(p.radius);
  w.put_array(p.inv_mass);
  w.put_array(p.inv_inertia);
  w.put_array(p.position);
  w.put_array(p.velocity);
  w.put_array(p.angular_velocity);
  w.put_array(p.force);
  w.put_array(p.torque);
  // Field by field: the struct's padding would make the file's bytes vary.
  // Four slots for every bead, whether it holds a set or not.
  std::vector<std::int32_t> slot_shape(p.size() * kWallSlots);
  std::vector<Vec3> slot_spring(slot_shape.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const WallSlots slots = p.wall_slots_of(i);
    for (int s = 0; s < kWallSlots; ++s) {
      slot_shape[i * kWallSlots + s] = slots.shape[s];
      slot_spring[i * kWallSlots + s] = slots.spring[s];
    }
  }
  w.put_array(slot_shape);
  w.put_array(slot_spring);
  const NeighborList& list = state.neighbors;
  w.put(list.skin);
  // In compressed rows, whatever the list's layout in memory: the format does
  // not depend on the kernels' vector width.
  const std::size_t rows = list.row_count();
  std::vector<std::uint32_t> offsets, partner, partner_id;
  std::vector<Vec3> springs, rolling_springs;
  const bool rolling = list.history_width == kRollingHistory;
  if (!list.slice_start.empty()) {
    offsets.assign(rows + 1, 0);
    for (std::size_t i = 0; i < rows; ++i) offsets[i + 1] = offsets[i] + list.row_length[i];
    partner.reserve(offsets[rows]), springs.reserve(offsets[rows]);
    for (std::size_t i = 0; i < rows; ++i)
      for (std::uint32_t k = 0; k < list.row_length[i]; ++k) {
        partner.push_back(list.neighbors[list.slot(i, k)]);
        springs.push_back(list.spring(list.slot(i, k)));
        if (rolling) rolling_springs.push_back(list.rolling_spring(list.slot(i, k)));
      }
  }
  w.put_array(offsets);
  w.put_array(partner);
  // The partners' stable ids: redundant with the indices, kept in the format
  // so that a reader can check the two against each other.
  partner_id.resize(partner.size());
  for (std::size_t k = 0; k < partner_id.size(); ++k) partner_id[k] = p.id[partner[k]];
  w.put_array(partner_id);
  w.put_array(springs);
  w.put_array(list.built_at);
  w.put_array(state.loads);
  w.put(state.diagnostics.contacts);
  w.put(state.diagnostics.wall_contacts);
  w.put(state.diagnostics.max_overlap_fraction);
  w.put(state.diagnostics.max_speed);
  w.put(state.overlap_beyond_steps);  // from version 3
  // From version 4: the contacts' history width, and with the EPSD rolling
  // resistance the rolling springs, of the wall slots and of the list's entries.
  w.put(std::uint32_t{list.history_width});
  if (rolling) {
    std::vector<Vec3> slot_rolling(p.size() * kWallSlots);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const WallRolling r = p.wall_rolling_of(i);
      for (int s = 0; s < kWallSlots; ++s) slot_rolling[i * kWallSlots + s] = r.spring[s];
    }
    w.put_array(slot_rolling);
    w.put_array(rolling_springs);
  }

  const std::vector<char>& payload = w.bytes();
  const std::vector<char> folder = record_bytes(record);
  const std::string version = padded_version();
  // The checksum covers the record and the payload.
  const std::uint64_t size = payload.size(), record_size = folder.size(),
                      hash = content_hash(payload.data(), payload.size(), content_hash(folder.data(), folder.size()));
  write_file_atomically(
      path,
      [&](std::ostream& out) {
        out.write(kMagic, 8);
        out.write(reinterpret_cast<const char*>(&kCheckpointVersion), 4);
        const std::uint32_t reserved = 0;
        out.write(reinterpret_cast<const char*>(&reserved), 4);
        out.write(reinterpret_cast<const char*>(&case_hash), 8);
        out.write(version.data(), 16);
        out.write(reinterpret_cast<const char*>(&record_size), 8);
        out.write(folder.data(), static_cast<std::streamsize>(folder.size()));
        out.write(reinterpret_cast<const char*>(&size), 8);
        out.write(reinterpret_cast<const char*>(&hash), 8);
        out.write(payload.data(), static_cast<std::streamsize>(payload.size()));
      },
      true);
}

std::optional<FolderRecord> read_checkpoint(const std::string& path, std::uint64_t case_hash,
                                            const std::string& case_name, State& state) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": no checkpoint to resume from");
  char magic[8];
  std::uint32_t version = 0, reserved = 0;
  std::uint64_t stored_case = 0, size = 0, hash = 0;
  char written_by[17] = {};
  in.read(magic, 8);
  in.read(reinterpret_cast<char*>(&version), 4);
  in.read(reinterpret_cast<char*>(&reserved), 4);
  in.read(reinterpret_cast<char*>(&stored_case), 8);
  in.read(written_by, 16);
  if (!in || std::memcmp(magic, kMagic, 8) != 0) throw InputError(path + ": not a blendem checkpoint");
  if (version < 1 || version > kCheckpointVersion)
    throw InputError(path + ": checkpoint format version " + std::to_string(version) + " (written by blendem " +
                     written_by + "); this blendem reads versions 1 to " + std::to_string(kCheckpointVersion));
  std::optional<FolderRecord> record;
  std::vector<char> folder;
  if (version >= 2) {
    std::uint64_t record_size = 0;
    in.read(reinterpret_cast<char*>(&record_size), 8);
    if (!in || record_size > kMaxRecordBytes) throw InputError(path + ": corrupt checkpoint (folder record)");
    folder.resize(record_size);
    if (!in.read(folder.data(), static_cast<std::streamsize>(record_size)))
      throw InputError(path + ": truncated checkpoint");
    record = record_from(folder, path);
  }
  in.read(reinterpret_cast<char*>(&size), 8);
  in.read(reinterpret_cast<char*>(&hash), 8);
  if (!in) throw InputError(path + ": truncated checkpoint");
  if (stored_case != case_hash) {
    if (record && record->case_name != case_name)
      throw InputError(path + ": the checkpoint is of case " + in_quotes(record->case_name) +
                       ", and the case.toml beside it is " +
                       (case_name.empty() ? std::string("another case") : "of case " + in_quotes(case_name)));
    throw InputError(path + ": the checkpoint belongs to another case (the case file has changed since it was "
                            "written)");
  }
  // Never trust a declared size before comparing it with the file's.
  const std::streamoff here = in.tellg();
  in.seekg(0, std::ios::end);
  const std::streamoff end = in.tellg();
  in.seekg(here);
  if (here < 0 || end < here || size != static_cast<std::uint64_t>(end - here))
    throw InputError(path + ": truncated or corrupt checkpoint (its size does not match its header)");
  std::vector<char> payload(size);
  if (!in.read(payload.data(), static_cast<std::streamsize>(size))) throw InputError(path + ": truncated checkpoint");
  // (A version-1 file has no record: the seed is then the hash's own.)
  if (content_hash(payload.data(), payload.size(), content_hash(folder.data(), folder.size())) != hash)
    throw InputError(path + ": corrupt checkpoint (checksum mismatch)");

  Reader r(payload, path);
  State s;
  r.get(s.time);
  r.get(s.step);
  r.get(s.rebuilds);
  ParticleStore& p = s.particles;
  r.get_array(p.id);
  const std::uint64_t n = p.id.size();
  r.get_array(p.type, n);
  r.get_array(p.radius, n);
  r.get_array(p.inv_mass, n);
  r.get_array(p.inv_inertia, n);
  r.get_array(p.position, n);
  r.get_array(p.velocity, n);
  r.get_array(p.angular_velocity, n);
  r.get_array(p.force, n);
  r.get_array(p.torque, n);
  std::vector<std::int32_t> slot_shape;
  std::vector<Vec3> slot_spring;
  r.get_array(slot_shape, n * kWallSlots);
  r.get_array(slot_spring, n * kWallSlots);
  NeighborList& list = s.neighbors;
  r.get(list.skin);
  std::vector<std::uint32_t> offsets, partner, partner_id;
  std::vector<Vec3> springs;
  r.get_array(offsets, n + 1);
  r.get_array(partner);
  const std::uint64_t entries = partner.size();
  r.get_array(partner_id, entries);
  r.get_array(springs, entries);
  r.get_array(list.built_at, n);
  r.get_array(s.loads);
  r.get(s.diagnostics.contacts);
  r.get(s.diagnostics.wall_contacts);
  r.get(s.diagnostics.max_overlap_fraction);
  r.get(s.diagnostics.max_speed);
  if (version >= 3) r.get(s.overlap_beyond_steps);
  std::uint32_t width = kTangentialHistory;
  if (version >= 4) r.get(width);
  if (width != kTangentialHistory && width != kRollingHistory)
    throw InputError(path + ": corrupt checkpoint (history width)");
  std::vector<Vec3> slot_rolling, rolling_springs;
  if (width == kRollingHistory) {
    r.get_array(slot_rolling, n * kWallSlots);
    r.get_array(rolling_springs, entries);
  }
  if (!r.done()) throw InputError(path + ": corrupt checkpoint (trailing bytes)");
  p.wall_set.assign(n, kNoWallSet);
  p.wall_pool.clear();
  p.wall_rolling.clear();
  p.rolling_history = width == kRollingHistory;
  for (std::size_t i = 0; i < n; ++i) {
    WallRolling rolling;
    for (int s = 0; p.rolling_history && s < kWallSlots; ++s) rolling.spring[s] = slot_rolling[i * kWallSlots + s];
    WallSlots slots;
    for (int s = 0; s < kWallSlots; ++s) {
      const std::size_t k = i * kWallSlots + s;
      if (slot_shape[k] < kNoShape || slot_shape[k] >= static_cast<std::int32_t>(kMaxWallShapes))
        throw InputError(path + ": corrupt checkpoint (wall slot)");
      slots.shape[s] = static_cast<std::int16_t>(slot_shape[k]);
      slots.spring[s] = slot_spring[k];
    }
    p.set_wall_slots(i, slots, rolling);
  }
  // The checksum catches damage; these catch a file that is consistent but wrong.
  if (offsets.front() != 0 || offsets.back() != entries) throw InputError(path + ": corrupt checkpoint (neighbor list)");
  for (std::size_t i = 0; i < n; ++i)
    if (offsets[i] > offsets[i + 1]) throw InputError(path + ": corrupt checkpoint (neighbor list)");
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k)
      if (partner[k] >= n || partner[k] == i || partner_id[k] != p.id[partner[k]])
        throw InputError(path + ": corrupt checkpoint (neighbor index)");
  std::vector<char> seen(n, 0);
  for (std::uint32_t id : p.id) {
    if (id >= n || seen[id]) throw InputError(path + ": corrupt checkpoint (particle ids)");
    seen[id] = 1;
  }
  // A checkpoint of an older blendem lists each pair from both sides: the
  // upper side's entry is the exact negative of the lower's, and goes.
  std::vector<std::uint32_t> half_offsets(n + 1, 0), half_partner;
  std::vector<Vec3> half_springs, half_rolling;
  half_partner.reserve(entries), half_springs.reserve(entries);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k)
      if (partner[k] > i) {
        half_partner.push_back(partner[k]), half_springs.push_back(springs[k]);
        if (p.rolling_history) half_rolling.push_back(rolling_springs[k]);
      }
    half_offsets[i + 1] = static_cast<std::uint32_t>(half_partner.size());
  }
  list.history_width = width;
  // The rows' touching pairs at the build decide their lanes, and so the
  // order of the sums: found again, the lanes are those of the build.
  set_rows(half_offsets, half_partner, half_springs, list,
           touching_at_build(half_offsets, half_partner, list.built_at, p.radius), half_rolling);
  state = std::move(s);
  return record;
}

}  // namespace blendem
