#pragma once
// What the MPI files of parallel/ share (built with MPI only): the byte
// packing of records, a timer for the time in MPI, and the rebuild between
// neighbouring ranks (mpi_rebuild.cpp).
#include <mpi.h>

#include <chrono>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "blendem/parallel/mpi_ranks.hpp"

namespace blendem {
namespace mpi_detail {

static_assert(std::is_trivially_copyable_v<BeadRecord> && std::is_trivially_copyable_v<PairRecord> &&
              std::is_trivially_copyable_v<PartHeader> && std::is_trivially_copyable_v<BodyLoad>);

// Adds the wall time of its scope to a counter.
struct Timed {
  double& seconds;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  ~Timed() { seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); }
};

inline void check(int code, const char* what) {
  if (code != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + what + " failed");
}

template <class T>
inline void put(std::vector<char>& bytes, const T* data, std::size_t count) {
  const std::size_t at = bytes.size();
  bytes.resize(at + count * sizeof(T));
  if (count) std::memcpy(bytes.data() + at, data, count * sizeof(T));
}

template <class T>
inline void take(const char*& at, const char* end, T* data, std::size_t count) {
  if (static_cast<std::size_t>(end - at) < count * sizeof(T)) throw std::runtime_error("MPI: a short part");
  if (count) std::memcpy(data, at, count * sizeof(T));
  at += count * sizeof(T);
}

template <class T>
std::vector<T> records_in(const char*& at, const char* end) {
  if (at == end) return {};  // nothing from that rank
  std::uint64_t count = 0;
  take(at, end, &count, 1);
  std::vector<T> v(count);
  take(at, end, v.data(), count);
  return v;
}

template <class T>
void put_records(std::vector<char>& bytes, const std::vector<T>& v) {
  const std::uint64_t count = v.size();
  put(bytes, &count, 1);
  put(bytes, v.data(), v.size());
}

// A rebuild with the cut kept (mpi_rebuild.cpp): the migrants to their new
// owners with their wall slots and springs, the new ghosts from each rank's
// neighbours, the part laid out in its own arrays with its springs in the carry.
void rebuild_locally(const Model& model, MpiPart& part);

}  // namespace mpi_detail
}  // namespace blendem
