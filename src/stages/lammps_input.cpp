#include "stages/lammps_input.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sheardem {

std::string lammps_input(const Params& p, const LammpsRun& r) {
  const auto& s = p.system;
  const auto& c = p.contact;
  if (c.law != "hooke")  // (the peer of a Hertz deck would be pair_style granular hertz/material: not written)
    throw std::invalid_argument("sheardem: the LAMMPS peer input is written for contact.law = \"hooke\" only (this deck: \"" +
                                c.law + "\")");
  // gran/hooke/history: F_n = k_n delta - m_eff gamma_n v_n, F_t = -(k_t s + m_eff gamma_t v_t):
  // equal masses m = 1 give m_eff = 1/2, so gamma = eta / m_eff.
  const double m_eff = 0.5;
  const std::int64_t nh = s.n_particles / 2;
  const double strain_step = p.shear.rate * p.run.dt;
  std::int64_t every = r.thermo_every;
  if (every <= 0) every = std::max<std::int64_t>(1, std::min<std::int64_t>(r.measured_steps, std::llround(0.01 / strain_step)));
  std::string o;
  o += fmt::format(
      "# LAMMPS peer of the sheardem deck {} (written by `sheardem bench --lammps-input`).\n"
      "# Same scene: N = {}, phi = {}, d_small = {:.17g}, d_large = {:.17g}, m = 1, L = {:.17g};\n"
      "# k_n = k_t = {:.17g}, eta_n = {:.17g}, eta_t = {:.17g} (gamma = eta / m_eff, m_eff = 1/2), mu = {};\n"
      "# dt = {:.17g}, shear rate = {:.17g}, skin = {}. Units: m = 1, d_m = 1, t_m = eta_n / k_n.\n"
      "# Run: lmp -in THIS [-log FILE]   or   mpirun -np 2 lmp -in THIS\n\n",
      p.source, s.n_particles, s.phi, s.d_small, s.d_large, s.box_length, c.k_n, c.eta_n, c.eta_t, c.mu, p.run.dt,
      p.shear.rate, p.run.skin);
  o += "units           lj\ndimension       2\nboundary        p p p\natom_style      sphere\ncomm_modify     vel yes\n\n";
  o += fmt::format("region          box prism 0 {0:.17g} 0 {0:.17g} -0.5 0.5 0 0 0 units box\n", s.box_length);
  o += "create_box      2 box\n";
  o += fmt::format("create_atoms    1 random {} {} NULL\ncreate_atoms    2 random {} {} NULL\n", nh,
                   2 * s.seed + 1, s.n_particles - nh, 2 * s.seed + 2);
  o += fmt::format("set             type 1 diameter {:.17g}\nset             type 2 diameter {:.17g}\n", s.d_small,
                   s.d_large);
  o += "set             type * mass 1.0\n\n";
  o += fmt::format("neighbor        {} bin\nneigh_modify    delay 0 every 1 check yes\n\n", p.run.skin);
  o += "# relaxation of the random overlaps: soft repulsion, FIRE (LAMMPS' own)\n";
  o += fmt::format(
      "pair_style      soft 1.0\npair_coeff      1 1 1.0 {:.17g}\npair_coeff      2 2 1.0 {:.17g}\n"
      "pair_coeff      1 2 1.0 {:.17g}\n",
      s.d_small, s.d_large, 0.5 * (s.d_small + s.d_large));
  o += "fix             e2d all enforce2d\nthermo          1000\nmin_style       fire\n"
       "minimize        0.0 1.0e-4 20000 200000\n\n";
  o += "# shear: gran/hooke/history, Lees-Edwards by a deforming triclinic box\n";
  o += fmt::format("pair_style      gran/hooke/history {:.17g} {:.17g} {:.17g} {:.17g} {} 1\npair_coeff      * *\n",
                   c.k_n, c.k_t, c.eta_n / m_eff, c.eta_t / m_eff, c.mu);
  o += fmt::format("reset_timestep  0\ntimestep        {:.17g}\n", p.run.dt);
  o += "velocity        all set 0.0 0.0 0.0\n";
  o += fmt::format("velocity        all ramp vx 0.0 {:.17g} y 0.0 {:.17g} sum no units box\n",
                   s.box_length * p.shear.rate, s.box_length);
  o += fmt::format("fix             integ all nve/sphere disc\nfix             shear all deform 1 xy erate {:.17g} remap v flip yes\n"
                   "fix             e2d all enforce2d\n\n",
                   p.shear.rate);
  o += "compute         tdef all temp/deform\ncompute_modify  tdef extra/dof 0\ncompute         pr all pressure tdef\n"
       "compute         cn all contact/atom\ncompute         csum all reduce sum c_cn\n";
  o += fmt::format("variable        p equal (c_pr[1]+c_pr[2])/2.0/{0:.17g}\nvariable        sxy equal -c_pr[4]/{0:.17g}\n"
                   "variable        Z equal c_csum/atoms\n",
                   c.k_n);
  o += fmt::format("thermo_style    custom step v_p v_sxy c_tdef v_Z\nthermo_modify   norm no flush yes\nthermo          {}\n\n",
                   every);
  if (r.warm_steps > 0) o += fmt::format("run             {}\n", r.warm_steps);
  o += fmt::format("# the measured run: its \"Loop time\" line is the peer's speed\nrun             {}\n", r.measured_steps);
  return o;
}

}  // namespace sheardem
