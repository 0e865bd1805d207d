#include "run/lammps_export.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <stdexcept>

#include "core/constants.hpp"
#include "engine/engine.hpp"
#include "run/bed_preparation.hpp"

namespace shz::run {

DataBundle replicate_to_full_cell(const Model& m, const DataBundle& wedge_state, int& copies) {
  if (!m.cell.wedge.periodic()) {
    copies = 1;
    return wedge_state;
  }
  Engine we = make_engine(m);
  we.restore(wedge_state);
  const Particles& p = we.particles();
  copies = static_cast<int>(std::lround(2 * kPi / m.cell.wedge.angle));
  Particles q;
  const std::int64_t n = static_cast<std::int64_t>(p.size());
  for (int k = 0; k < copies; ++k) {
    const RotZ r = m.cell.wedge.rotation(k);
    for (std::size_t i = 0; i < p.size(); ++i) {
      q.add(k * n + p.id[i], p.species[i], p.radius[i], 1.0, r(p.x[i]));
      const std::size_t j = q.size() - 1;
      q.mass[j] = p.mass[i];
      q.inv_mass[j] = p.inv_mass[i];
      q.inv_inertia[j] = p.inv_inertia[i];
      q.motion[j] = p.motion[i];
      q.v[j] = r(p.v[i]);
      q.w[j] = r(p.w[i]);
    }
  }
  Engine fe(std::move(q), m.cell.walls(), Wedge{}, m.table, m.engine_config());
  m.cell.set_disk_omega(fe, m.omega);
  fe.invalidate();
  return fe.save();
}

void write_lammps_data(const std::string& file, const Model& m, const DataBundle& full, const std::string& title) {
  const auto& id = full.ints("engine/id");
  const auto& sp = full.ints("engine/species");
  const auto& mo = full.bytes("engine/motion");
  const auto& R = full.doubles("engine/radius");
  const auto& mass = full.doubles("engine/mass");
  const auto& x = full.doubles("engine/x");
  const auto& v = full.doubles("engine/v");
  const auto& w = full.doubles("engine/w");
  const std::size_t n = id.size();
  // Types: 1 A free, 2 A glued rotating, 3 A glued still, 4 B free, 5 B rotating, 6 B still.
  auto type_of = [&](std::size_t i) { return 1 + 3 * static_cast<int>(sp[i]) + static_cast<int>(mo[i]); };
  double zmax = 0;
  for (std::size_t i = 0; i < n; ++i) zmax = std::max(zmax, x[3 * i + 2] + R[i]);
  const double ro = m.cell.params.outer_radius;
  std::ofstream f(file);
  if (!f) throw std::runtime_error("cannot write the LAMMPS data file '" + file + "'");
  f << std::setprecision(17);
  f << title << "\n\n"
    << n << " atoms\n6 atom types\n\n"
    << -1.02 * ro << " " << 1.02 * ro << " xlo xhi\n"
    << -1.02 * ro << " " << 1.02 * ro << " ylo yhi\n"
    << -0.002 << " " << std::max(0.1, 3 * zmax) << " zlo zhi\n\nAtoms # sphere\n\n";
  for (std::size_t i = 0; i < n; ++i) {
    const double d = 2 * R[i];
    const double rho = mass[i] / (kPi / 6 * d * d * d);
    f << id[i] + 1 << " " << type_of(i) << " " << d << " " << rho << " " << x[3 * i] << " " << x[3 * i + 1] << " "
      << x[3 * i + 2] << " 0 0 0\n";
  }
  f << "\nVelocities\n\n";
  for (std::size_t i = 0; i < n; ++i)
    f << id[i] + 1 << " " << v[3 * i] << " " << v[3 * i + 1] << " " << v[3 * i + 2] << " " << w[3 * i] << " "
      << w[3 * i + 1] << " " << w[3 * i + 2] << "\n";
  // Parameters for bench/lammps/shear_cell.in, as LAMMPS variables.
  std::ofstream g(file + ".params");
  if (!g) throw std::runtime_error("cannot write '" + file + ".params'");
  g << std::setprecision(17);
  g << "# written by shearzone (--write-lammps); included by the inputs in bench/lammps and bench/liggghts\n";
  const PairParams& AA = m.table.pair(0, 0);
  const PairParams& BB = m.table.pair(1, 1);
  const PairParams& AB = m.table.pair(0, 1);
  const PairParams& wA = m.table.wall(0);
  const PairParams& wB = m.table.wall(1);
  auto mean_mass = [&](int s) {
    const double d = m.species[s].diameter;
    return m.species[s].density * kPi / 6 * d * d * d;
  };
  const double mA = mean_mass(0), mB = mean_mass(1);
  const double nu = m.species[0].material.poisson_ratio;
  g << "variable dt equal " << m.dt << "\n"
    << "variable skin equal " << m.skin << "\n"
    << "variable omega equal " << m.omega << "\n"
    << "variable Ro equal " << ro << "\n"
    << "variable Rs equal " << m.cell.params.split_radius << "\n"
    << "variable Rin equal " << m.cell.inner_radius << "\n"
    << "variable gravity equal " << m.config.cell.gravity << "\n"
    << "variable nu equal " << nu << "\n";
  // LAMMPS (29 Sep 2021) hertz/material forms E* from the E and nu given for a
  // pair of types as E / (2 (1 - nu^2)) (pair_style granular) but as
  // E / (2 (1 - nu)) for fix wall/gran (checked with a sphere resting on each:
  // see bench/lammps/README.md); these E reproduce SPEC's E* for every
  // species pair and wall. The Mindlin stiffness is given explicitly as
  // 8 G* (LAMMPS multiplies it by the contact radius a = sqrt(R* xi)), because
  // the wall fix's NULL default does not give 8 G*.
  auto lmpE = [&](const PairParams& pp) { return 2 * (1 - nu * nu) * pp.E_star; };
  auto lmpEw = [&](const PairParams& pp) { return 2 * (1 - nu) * pp.E_star; };
  g << "variable E_AA equal " << lmpE(AA) << "\n"
    << "variable E_BB equal " << lmpE(BB) << "\n"
    << "variable E_AB equal " << lmpE(AB) << "\n"
    << "variable E_wA equal " << lmpEw(wA) << "\n"
    << "variable E_wB equal " << lmpEw(wB) << "\n"
    << "variable kt_AA equal " << 8 * AA.G_star << "\n"
    << "variable kt_BB equal " << 8 * BB.G_star << "\n"
    << "variable kt_AB equal " << 8 * AB.G_star << "\n"
    << "variable kt_wA equal " << 8 * wA.G_star << "\n"
    << "variable kt_wB equal " << 8 * wB.G_star << "\n"
    << "variable mu_AA equal " << AA.mu << "\n"
    << "variable mu_BB equal " << BB.mu << "\n"
    << "variable mu_AB equal " << AB.mu << "\n"
    << "variable mu_wA equal " << wA.mu << "\n"
    << "variable mu_wB equal " << wB.mu << "\n";
  // viscoelastic damping: F = eta_n0 * a * m_eff * v_n, a = sqrt(R* xi); SPEC's Brilliantov term
  // is 2 A_n E* a v_n, so eta_n0 = 2 A_n E* / m_eff, exact for pairs of mean-size particles.
  g << "variable eta_AA equal " << 2 * AA.A_n * AA.E_star / (mA * mA / (mA + mA)) << "\n"
    << "variable eta_BB equal " << 2 * BB.A_n * BB.E_star / (mB * mB / (mB + mB)) << "\n"
    << "variable eta_AB equal " << 2 * AB.A_n * AB.E_star / (mA * mB / (mA + mB)) << "\n"
    << "variable eta_wA equal " << 2 * wA.A_n * wA.E_star / mA << "\n"
    << "variable eta_wB equal " << 2 * wB.A_n * wB.E_star / mB << "\n";
  // The raw material values, for codes that take E, nu and mu per type
  // (LIGGGHTS' fix property/global) and form the pair values themselves.
  g << "variable E_A equal " << m.species[0].material.youngs_modulus << "\n"
    << "variable E_B equal " << m.species[1].material.youngs_modulus << "\n"
    << "variable mu_A equal " << m.species[0].material.friction << "\n"
    << "variable mu_B equal " << m.species[1].material.friction << "\n"
    << "variable A_n equal " << AA.A_n << "\n"
    << "variable m_A equal " << mA << "\n"
    << "variable m_B equal " << mB << "\n"
    << "variable Estar_wA equal " << wA.E_star << "\n"
    << "variable Estar_wB equal " << wB.E_star << "\n";
}


}  // namespace shz::run
