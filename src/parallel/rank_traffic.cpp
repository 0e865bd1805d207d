#include "parallel/rank_traffic.hpp"

#include <algorithm>
#include <sstream>

#include "parallel/communicator.hpp"

namespace shz::parallel {

TrafficCounters TrafficCounters::of(const SectorDomain& d) {
  TrafficCounters c;
  c.halo = d.halo().bytes_sent();
  c.rebuilds = d.rebuild_bytes();
  c.gathers = d.gather_bytes();
  c.steps = d.halo().exchanges();
  c.ghosts = d.halo().ghosts();
  return c;
}

TrafficCounters TrafficCounters::since(const TrafficCounters& before) const {
  TrafficCounters c = *this;
  c.halo -= before.halo;
  c.rebuilds -= before.rebuilds;
  c.gathers -= before.gathers;
  c.steps -= before.steps;
  return c;  // ghosts: the number held now
}

TrafficSummary TrafficSummary::over_ranks(const TrafficCounters& mine) {
  TrafficSummary s;
  s.ranks = size();
  const double steps = static_cast<double>(std::max(1L, mine.steps));
  auto over = [&](double v) { return MeanMax{sum_all(v) / s.ranks, max_all(v)}; };
  s.halo = over(static_cast<double>(mine.halo) / steps);
  s.rebuilds = over(static_cast<double>(mine.rebuilds) / steps);
  s.gathers = over(static_cast<double>(mine.gathers) / steps);
  s.ghosts = over(static_cast<double>(mine.ghosts));
  return s;
}

std::string TrafficSummary::describe() const {
  std::ostringstream os;
  os.precision(4);
  auto mm = [&](const MeanMax& v) { os << v.mean << " / " << v.max; };
  os << ranks << " ranks, bytes sent per step and rank (mean / largest): ghost exchange ";
  mm(halo);
  os << ", rebuilds ";
  mm(rebuilds);
  os << ", whole-cell gathers ";
  mm(gathers);
  os << "; ghosts per rank ";
  mm(ghosts);
  return os.str();
}

}  // namespace shz::parallel
