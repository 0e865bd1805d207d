#pragma once
// The halo of a team that splits the particles among its members: what each
// member reads of the particles it does not own (its imports), and how they
// reach it. Each member copies the x, v, w of its particles that others
// import (its exports) into an export buffer; each importer copies them from
// its owners' buffers into its entries of the particle arrays' tail (indices
// n and up), where its pair lists address them, so that no member reads
// another's particle arrays. Radius and species, which change only when the
// particles are re-sorted, are copied once per build of the halo.
//
// The members are the threads of one process (engine/thread_ownership.hpp
// builds their halo; Engine runs the exchange). Only export_from() and
// import_into() touch more than one member's data, so MPI ranks can keep
// ghost particles in the same layout: a rank holds its own member, receives
// its peers' export buffers as messages where a thread reads them, and
// unpacks them into the same tail (docs/architecture.md, "Threads and the
// halo").
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "core/vec3.hpp"
#include "engine/particles.hpp"

namespace shz {

class Halo {
 public:
  struct Member {
    // The others' particles it reads, ascending, at particle index
    // tail_start + base + e; for each, its owner and its slot in the owner's
    // exports.
    std::vector<std::int32_t> imported, import_from, import_slot;
    long base = 0;
    // Its particles that others import, ascending, and two export buffers of
    // their x, v, w: one exchange reads one while the particle loop before
    // it writes the next exchange's into the other (exports_ready()).
    std::vector<std::int32_t> exported;
    std::array<std::vector<Vec3>, 2> ex, ev, ew;
    void clear();  // keeps the storage: a build after every rebuild would otherwise allocate afresh
  };

  // Built in three steps: clear(members); want(m, i) for every particle i
  // that member m reads (any order, repeats allowed); build(n, owner), where
  // owner(i) is the member owning particle i and the tail starts at particle
  // index n. Storage is kept from build to build.
  void clear(int members);
  void want(int m, std::int32_t i) { member_[m].imported.push_back(i); }
  void build(long n, const std::function<int(std::int32_t)>& owner);
  int members() const { return static_cast<int>(member_.size()); }
  const Member& member(int m) const { return member_[m]; }
  long size() const { return size_; }  // all imports: the tail's length
  long tail_start() const { return n_; }
  // The tail index of particle i, which member m imports.
  std::int32_t tail_index(int m, std::int32_t i) const;
  // The particle that index j of member m's pairs stands for: j itself
  // below the tail, else the import there.
  std::int32_t particle_at(int m, std::int32_t j) const {
    return j < n_ ? j : member_[m].imported[j - n_ - member_[m].base];
  }

  // The particle arrays that the pair kernel reads (x, v, w, radius,
  // species) grown to hold the tail, or trimmed back to the n particles
  // (before a re-sort, and between runs). Capacity is kept with some room,
  // so that a rebalance's few more imports do not reallocate.
  void grow_tail(Particles& p);
  void trim_tail(Particles& p);

  // Member m's exports into the buffer that the next import reads.
  void export_from(int m, const Particles& p);
  // Member m's imports into its tail entries from their owners' buffers:
  // x, v, w, and radius and species unless the tail still holds them.
  void import_into(int m, Particles& p) const;

  // Writes member m's exports of the exchange after the current one (the
  // other buffer) as a particle loop gives its particles their final x, v, w.
  class ExportCursor {
   public:
    ExportCursor() = default;  // exports nothing
    ExportCursor(Member& f, int buffer)
        : list_(f.exported.data()), n_(f.exported.size()), x_(f.ex[buffer].data()), v_(f.ev[buffer].data()),
          w_(f.ew[buffer].data()), next_(n_ > 0 ? list_[0] : -1) {}
    // For every particle of the member, in ascending order.
    void offer(long i, const Vec3& x, const Vec3& v, const Vec3& w) {
      if (i != next_) return;
      x_[k_] = x;
      v_[k_] = v;
      w_[k_] = w;
      ++k_;
      next_ = k_ < n_ ? list_[k_] : -1;
    }

   private:
    const std::int32_t* list_ = nullptr;
    std::size_t n_ = 0, k_ = 0;
    Vec3 *x_ = nullptr, *v_ = nullptr, *w_ = nullptr;
    long next_ = -1;
  };
  ExportCursor next_exports(int m) { return ExportCursor(member_[m], 1 - buffer_); }

  // Whether the exports the next exchange reads are written already (by the
  // particle loop before it, through next_exports): then it needs no export
  // and no barrier between the exports and the imports.
  bool exports_ready() const { return exports_ready_; }
  // Serial, after an exchange in which every member imported: the tail now
  // holds the imports' radius and species; next_exported: the particle loop
  // wrote the next exchange's exports, whose buffer becomes the current one.
  void exchanged(bool next_exported);
  // The particles were changed or moved: nothing in the tail or in the
  // buffers is current.
  void forget() {
    tail_static_ = false;
    exports_ready_ = false;
  }

  std::size_t bytes() const;

 private:
  std::vector<Member> member_;
  long n_ = 0;     // where the tail starts
  long size_ = 0;  // the tail's length
  int buffer_ = 0;  // the export buffer the next import reads
  bool exports_ready_ = false;
  bool tail_static_ = false;  // the tail holds the imports' radius and species
};

}  // namespace shz
