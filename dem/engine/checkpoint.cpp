// Checkpoint of a Simulation: every mutable field as a flat binary blob (native byte order, with a
// magic number, a format version and the fingerprint of the specimen and parameters). Restoring it into
// a Simulation built from the same specimen and parameters continues the run bitwise identically,
// because every array the time loop reads is restored exactly (including the neighbour list, the
// reference positions of the Verlet skin and the last forces used by the first half-kick).
#include <fmt/format.h>

#include <cstring>
#include <fstream>
#include <iterator>

#include "engine/parallel.h"
#include "engine/simulation.h"

namespace rockdem {
namespace {

constexpr std::uint64_t kMagic = 0x6b63656d6b636f72ULL;  // "rockmeck"
constexpr std::uint64_t kVersion = 3;  // 2: the contact list holds every intact bond's pair (fused bonds);
                                       // 3: local damping torques, bond_only rest overlaps

class Writer {
 public:
  explicit Writer(std::vector<std::uint8_t>& out) : out_(out) {}
  void raw(const void* p, std::size_t bytes) {
    const std::size_t at = out_.size();
    out_.resize(at + bytes);
    if (bytes) std::memcpy(out_.data() + at, p, bytes);
  }
  template <class T>
  void value(const T& v) {
    raw(static_cast<const void*>(&v), sizeof(T));
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    value<std::uint64_t>(v.size());
    if (!v.empty()) raw(static_cast<const void*>(v.data()), v.size() * sizeof(T));
  }

 private:
  std::vector<std::uint8_t>& out_;
};

class Reader {
 public:
  explicit Reader(const std::vector<std::uint8_t>& in) : in_(in) {}
  void raw(void* p, std::size_t bytes) {
    if (pos_ + bytes > in_.size()) throw std::runtime_error("checkpoint: truncated data");
    std::memcpy(p, in_.data() + pos_, bytes);
    pos_ += bytes;
  }
  template <class T>
  void value(T& v) {
    raw(static_cast<void*>(&v), sizeof(T));
  }
  template <class T>
  void vec(std::vector<T>& v) {
    std::uint64_t n = 0;
    value(n);
    if (n * sizeof(T) > in_.size() - pos_) throw std::runtime_error("checkpoint: truncated data");
    v.resize(n);
    if (n) raw(static_cast<void*>(v.data()), n * sizeof(T));
  }
  bool done() const { return pos_ == in_.size(); }

 private:
  const std::vector<std::uint8_t>& in_;
  std::size_t pos_ = 0;
};

}  // namespace

// One list of every persistent field, used for both directions so that they cannot drift apart.
template <class IO>
void Simulation::transfer(IO& io) {
  io.value(time_); io.value(step_); io.value(rebuilds_); io.value(dt_); io.value(dt_crit_); io.value(max_moved_);
  io.value(rmin_); io.value(events_seen_); io.value(rebuild_requested_);
  io.value(e_boundary_); io.value(e_dashpot_); io.value(e_friction_); io.value(e_local_); io.value(e_released_);
  io.value(e_initial_);
  io.vec(fdamp_);
  io.vec(tdamp_);
  auto& p = p_;
  io.vec(p.x); io.vec(p.v); io.vec(p.w); io.vec(p.f); io.vec(p.t);
  io.vec(p.r); io.vec(p.m); io.vec(p.inertia); io.vec(p.fixed); io.vec(p.broken); io.vec(p.x_ref); io.vec(p.r_ref);
  auto& c = c_;
  io.vec(c.i); io.vec(c.j); io.vec(c.hist); io.vec(c.ft); io.vec(c.touching);
  auto& wc = wc_;
  io.vec(wc.p); io.vec(wc.wall); io.vec(wc.hist); io.vec(wc.f); io.vec(wc.t); io.vec(wc.touching);
  auto& b = bonds_;
  io.vec(b.radius); io.vec(b.area); io.vec(b.inertia); io.vec(b.polar); io.vec(b.kn); io.vec(b.ks);
  io.vec(b.fn); io.vec(b.mn); io.vec(b.fs); io.vec(b.ms); io.vec(b.ft); io.vec(b.broken); io.vec(b.rest);
  io.value(b.intact);
  io.vec(walls_);
  io.vec(events_);
}

std::vector<std::uint8_t> Simulation::save_state() const {
  std::vector<std::uint8_t> out;
  Writer w(out);
  w.value(kMagic);
  w.value(kVersion);
  w.value(fingerprint_);
  // transfer() only reads through a Writer.
  const_cast<Simulation*>(this)->transfer(w);
  return out;
}

void Simulation::restore_state(const std::vector<std::uint8_t>& blob) {
  Reader r(blob);
  std::uint64_t magic = 0, version = 0, fp = 0;
  r.value(magic);
  r.value(version);
  r.value(fp);
  if (magic != kMagic || version != kVersion)
    throw std::runtime_error("checkpoint: not a rockdem engine checkpoint (or another format version)");
  if (fp != fingerprint_)
    throw std::runtime_error("checkpoint: it was saved from another specimen or other bonds than this Simulation's");
  transfer(r);
  if (!r.done()) throw std::runtime_error("checkpoint: trailing data");
  // Derived lists (per-particle contact lists, per-chunk buffers) from the restored contacts.
  const std::size_t n = p_.size();
  wcsr_start_.assign(n + 1, 0);
  for (std::size_t k = 0; k < wc_.size(); ++k) ++wcsr_start_[wc_.p[k] + 1];
  for (std::size_t k = 0; k < n; ++k) wcsr_start_[k + 1] += wcsr_start_[k];
  c_.bond.resize(c_.size());
  build_contact_csr();
  map_bonds_to_contacts();
  csum_.resize(chunk_count(c_.size()));
  wsum_.resize(chunk_count(wc_.size(), 64));
}

void Simulation::write_checkpoint(const std::string& path) const {
  const auto blob = save_state();
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error(fmt::format("checkpoint: cannot write '{}'", tmp));
    f.write(reinterpret_cast<const char*>(blob.data()), static_cast<std::streamsize>(blob.size()));
    if (!f) throw std::runtime_error(fmt::format("checkpoint: write to '{}' failed", tmp));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error(fmt::format("checkpoint: cannot rename '{}' to '{}'", tmp, path));
}

void Simulation::read_checkpoint(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(fmt::format("checkpoint: cannot read '{}'", path));
  const std::vector<std::uint8_t> blob((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  restore_state(blob);
}

}  // namespace rockdem
