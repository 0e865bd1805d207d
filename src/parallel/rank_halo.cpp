#include "parallel/rank_halo.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "parallel/communicator.hpp"

namespace shz::parallel {

namespace {
constexpr std::size_t kRecord = 3 * sizeof(Vec3);  // x, v, w
}

void RankHalo::build(const std::vector<std::int64_t>& gidx, const std::vector<std::int32_t>& ghosts,
                     const std::vector<int>& owner, int ranks) {
  std::vector<std::vector<std::int32_t>> imp(static_cast<std::size_t>(ranks));
  for (std::size_t k = 0; k < ghosts.size(); ++k) imp[static_cast<std::size_t>(owner[k])].push_back(ghosts[k]);
  // Requests: the global indices each owner is to send, ascending (the
  // local order is the global one).
  std::vector<std::vector<char>> req(static_cast<std::size_t>(ranks));
  for (int r = 0; r < ranks; ++r) {
    auto& b = req[static_cast<std::size_t>(r)];
    b.resize(imp[static_cast<std::size_t>(r)].size() * sizeof(std::int64_t));
    for (std::size_t e = 0; e < imp[static_cast<std::size_t>(r)].size(); ++e) {
      const std::int64_t g = gidx[static_cast<std::size_t>(imp[static_cast<std::size_t>(r)][e])];
      std::memcpy(b.data() + e * sizeof g, &g, sizeof g);
    }
  }
  const auto got = all_to_all(req);
  peers_.clear();
  exports_.clear();
  imports_.clear();
  for (int r = 0; r < ranks; ++r) {
    const auto& in = got[static_cast<std::size_t>(r)];
    std::vector<std::int32_t> ex(in.size() / sizeof(std::int64_t));
    for (std::size_t e = 0; e < ex.size(); ++e) {
      std::int64_t g = 0;
      std::memcpy(&g, in.data() + e * sizeof g, sizeof g);
      const auto it = std::lower_bound(gidx.begin(), gidx.end(), g);
      if (it == gidx.end() || *it != g) throw std::logic_error("rank halo: a ghost requested from a rank that lacks it");
      ex[e] = static_cast<std::int32_t>(it - gidx.begin());
    }
    if (ex.empty() && imp[static_cast<std::size_t>(r)].empty()) continue;
    peers_.push_back(r);
    exports_.push_back(std::move(ex));
    imports_.push_back(std::move(imp[static_cast<std::size_t>(r)]));
  }
  send_.assign(peers_.size(), {});
  recv_.assign(peers_.size(), {});
  for (std::size_t k = 0; k < peers_.size(); ++k) {
    send_[k].resize(exports_[k].size() * kRecord);
    recv_[k].resize(imports_[k].size() * kRecord);
  }
}

void RankHalo::exchange(Particles& p) {
  for (std::size_t k = 0; k < peers_.size(); ++k) {
    char* o = send_[k].data();
    for (std::int32_t i : exports_[k]) {
      std::memcpy(o, &p.x[static_cast<std::size_t>(i)], sizeof(Vec3));
      std::memcpy(o + sizeof(Vec3), &p.v[static_cast<std::size_t>(i)], sizeof(Vec3));
      std::memcpy(o + 2 * sizeof(Vec3), &p.w[static_cast<std::size_t>(i)], sizeof(Vec3));
      o += kRecord;
    }
    bytes_sent_ += static_cast<long long>(send_[k].size());
  }
  parallel::exchange(peers_, send_, recv_);
  ++exchanges_;
  for (std::size_t k = 0; k < peers_.size(); ++k) {
    const char* in = recv_[k].data();
    for (std::int32_t j : imports_[k]) {
      std::memcpy(&p.x[static_cast<std::size_t>(j)], in, sizeof(Vec3));
      std::memcpy(&p.v[static_cast<std::size_t>(j)], in + sizeof(Vec3), sizeof(Vec3));
      std::memcpy(&p.w[static_cast<std::size_t>(j)], in + 2 * sizeof(Vec3), sizeof(Vec3));
      in += kRecord;
    }
  }
}

long RankHalo::ghosts() const {
  long n = 0;
  for (const auto& v : imports_) n += static_cast<long>(v.size());
  return n;
}

std::size_t RankHalo::bytes() const {
  std::size_t b = peers_.capacity() * sizeof(int);
  for (const auto* lists : {&exports_, &imports_})
    for (const auto& v : *lists) b += v.capacity() * sizeof(std::int32_t);
  for (const auto* bufs : {&send_, &recv_})
    for (const auto& v : *bufs) b += v.capacity();
  return b;
}

}  // namespace shz::parallel
