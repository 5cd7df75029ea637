// The contact laws' contract, and the law of the paper (Sec. II).
//
// A contact law is a small value type with
//   template <bool Tangential = true>
//   KOKKOS_INLINE_FUNCTION ContactOutput evaluate(const ContactInput&, double dt) const;
//   KOKKOS_INLINE_FUNCTION double reach(double ri, double rj) const;
//   KOKKOS_INLINE_FUNCTION bool frictional() const;
// (evaluate<false>: the law without its tangential part, for a scene without friction, Modelled
// below; for a law that is not frictional it gives evaluate<true>'s bits.)
// that the force kernels (kernels/forces.hpp) call once per pair, in the slot of its owner
// (kernels/neighbor_list.hpp), and that a test can call alone on two disks. Its contract, which
// the kernels rely on and tests/kernels/test_contact_law.cpp checks for every law:
//  (a) Branch-free: every value is computed and the cases (separated, sliding, frictionless) are
//      selected at the end with `c ? a : b` on values and `&`, `|` on bools, never `if`, `&&`, `||`
//      on the pair. The newton kernel runs the law over a block of slots in one SIMD loop; a branch
//      stops g++ 12 from vectorizing it (measured 2.3x slower). A selected value is the same
//      arithmetic a branch would do, bit for bit.
//  (b) A separated pair (|r_ij| >= reach(r_i, r_j)) with no spring (s = 0) gives +0.0 in every
//      output (not -0.0: a sum that starts at +0 and adds +0 is unchanged, so the kernels may add
//      such a pair or leave it out without moving a bit: the newton kernel's near slots).
//  (c) Contact begins at reach(r_i, r_j): r_i + r_j for the laws here. The neighbour list holds the
//      pairs within the reach plus the skin, the near slots those within it plus the margin.
//  (d) The law owns every per-pair number: forces, torques, the new spring, the dissipation and
//      the springs' elastic energies (the kernels only sum them); i and j swapped (and the input
//      spring negated) negate the force and the spring and swap the torques, bit for bit (after a
//      reordering the other disk may own the pair).
//
// The laws' shared core (SpringDashpot below): normal and tangential spring-dashpot forces of the
// pair's coefficients, Coulomb slip; the paper's law (HookeLaw, Sec. II) gives it constant
// coefficients, physics/hertz_law.hpp ones that grow with the overlap. Tangential rule (the same as LAMMPS gran/hooke/history, so the peer comparison is like for
// like, except at the first step of a sliding contact, see (4)):
#pragma once
#include "core/kokkos_compat.hpp"
#include "physics/pair_outputs.hpp"

namespace sheardem {

struct ContactInput {
  double dx, dy;        // r_i - r_j (minimum image)
  double ri, rj;        // radii
  double dvx, dvy;      // u_i - u_j, full velocities (mean flow included)
  double wi, wj;        // spins
  double sx, sy;        // spring before this step (in the stored frame)
};

// One member per row of the pair output table (physics/pair_outputs.hpp), in its order.
struct ContactOutput {
#define SHEARDEM_PAIR_MEMBER(member, type, role, slot) type member;
  SHEARDEM_PAIR_OUTPUTS(SHEARDEM_PAIR_MEMBER)
#undef SHEARDEM_PAIR_MEMBER
};

// The pair's geometry: separation, unit normal from j to i, overlap.
struct ContactGeometry {
  bool touching;
  double r, nx, ny, xi;
};
KOKKOS_INLINE_FUNCTION ContactGeometry contact_geometry(const ContactInput& in) {
  const double rsum = in.ri + in.rj;
  const double r2 = in.dx * in.dx + in.dy * in.dy;
  ContactGeometry g;
  g.touching = r2 < rsum * rsum;
  g.r = kmath::sqrt(r2);
  const double inv_r = 1.0 / g.r;
  g.nx = in.dx * inv_r;
  g.ny = in.dy * inv_r;
  g.xi = rsum - g.r;
  return g;
}

// The spring-dashpot contact with Coulomb slip, of one pair's coefficients at this step (the
// rule above): every output but the elastic energies, which the law adds (its springs' shape).
struct SpringDashpot {
  double k_n, eta_n, k_t, eta_t, mu;
  bool frictional;

  // Written without branches on the pair (every value is computed, the separated and sliding
  // cases are selected at the end) so that a loop over pairs vectorizes (kernels/forces.hpp);
  // a selected value is the same arithmetic as a branch would do, bit for bit. Tangential = false
  // (a scene without friction, Modelled below) leaves the tangential part out at compile time: its
  // outputs are then the +0 that a law without a frictional part selects, bit for bit.
  template <bool Tangential = true>
  KOKKOS_INLINE_FUNCTION ContactOutput evaluate(const ContactInput& in, const ContactGeometry& g, double dt) const {
    ContactOutput out;
    const bool touching = g.touching;
    const double nx = g.nx, ny = g.ny, xi = g.xi;
    const double vn = in.dvx * nx + in.dvy * ny;
    const double fn = k_n * xi - eta_n * vn;
    double fx = fn * nx, fy = fn * ny;
    bool fr = false, sliding = false;
    double sx = 0.0, sy = 0.0, ti = 0.0, tj = 0.0, diss_t = 0.0, e_old = 0.0;
    if constexpr (Tangential) {
      // friction, computed for every law and kept only by a frictional one (a branch here would
      // stop the vector loop)
      fr = frictional;
      // velocity of i's contact point relative to j's: dv - (ri wi + rj wj) t, t = z x n
      const double wsum = in.ri * in.wi + in.rj * in.wj;
      const double vcx = in.dvx + wsum * ny;
      const double vcy = in.dvy - wsum * nx;
      const double vcn = vcx * nx + vcy * ny;
      const double vtx = vcx - vcn * nx, vty = vcy - vcn * ny;
      sx = in.sx + vtx * dt;
      sy = in.sy + vty * dt;
      const double sn = sx * nx + sy * ny;
      sx -= sn * nx;
      sy -= sn * ny;
      e_old = 0.5 * k_t * (in.sx * in.sx + in.sy * in.sy);
      double ftx = -k_t * sx - eta_t * vtx, fty = -k_t * sy - eta_t * vty;
      const double ft2 = ftx * ftx + fty * fty;
      const double cap = mu * kmath::fabs(fn);
      sliding = fr & (ft2 > cap * cap);
      // sliding: f_t scaled to magnitude mu |f_n|, the spring reset to what gives that force
      const double scale = cap / kmath::sqrt(ft2);  // (used only when sliding)
      const double ftx_s = ftx * scale, fty_s = fty * scale;
      ftx = sliding ? ftx_s : ftx;
      fty = sliding ? fty_s : fty;
      const double kt = k_t > 0.0 ? k_t : 1.0;  // (k_t = 0: no spring to reset)
      const double reset_x = -(ftx + eta_t * vtx) / kt, reset_y = -(fty + eta_t * vty) / kt;
      // (two selects, not one on `sliding & (k_t > 0.0)`: with a k_t that varies by pair, the
      // Hertz law's, g++ 12 makes that conjunction a branch and stops vectorizing the loop)
      const double keep_x = k_t > 0.0 ? reset_x : sx, keep_y = k_t > 0.0 ? reset_y : sy;
      sx = sliding ? keep_x : sx;
      sy = sliding ? keep_y : sy;
      // work done on the contact by the relative motion minus the change of spring energy
      diss_t = -(ftx * vtx + fty * vty) * dt - (0.5 * k_t * (sx * sx + sy * sy) - e_old);
      const double fx_t = fx + ftx, fy_t = fy + fty;  // (every arm of a select is a value: no
      fx = fr ? fx_t : fx;                             //  arithmetic under a condition)
      fy = fr ? fy_t : fy;
      // torque on i from f_t at its contact point -ri n: (-ri n) x f_t; on j: (rj n) x (-f_t)
      const double nxft = nx * fty - ny * ftx;
      ti = -in.ri * nxft;
      tj = -in.rj * nxft;
    }
    // separated: no force, the spring is cleared and its energy is lost
    out.touching = touching;
    out.sliding = touching & sliding;
    out.fx = touching ? fx : 0.0;
    out.fy = touching ? fy : 0.0;
    out.ti = touching & fr ? ti : 0.0;
    out.tj = touching & fr ? tj : 0.0;
    out.sx = touching & fr ? sx : 0.0;
    out.sy = touching & fr ? sy : 0.0;
    out.fn = touching ? fn : 0.0;
    out.xi = touching ? xi : 0.0;
    out.vn = touching ? vn : 0.0;
    const double diss_n = eta_n * vn * vn * dt;
    out.diss_normal = touching ? diss_n : 0.0;
    out.diss_tangential = touching ? (fr ? diss_t : 0.0) : e_old;
    out.diss_sliding = out.sliding ? diss_t : 0.0;
    return out;
  }
};

// The paper's law: constant coefficients, the springs' energies k xi^2 / 2 and k_t |s|^2 / 2.
struct HookeLaw {
  double k_n = 0, eta_n = 0, k_t = 0, eta_t = 0, mu = 0;

  // (& and |, not && and ||: no branch in a vector loop)
  KOKKOS_INLINE_FUNCTION bool frictional() const { return (mu > 0.0) & ((k_t > 0.0) | (eta_t > 0.0)); }
  // contact at r_i + r_j, nothing beyond
  KOKKOS_INLINE_FUNCTION double reach(double ri, double rj) const { return ri + rj; }

  template <bool Tangential = true>
  KOKKOS_INLINE_FUNCTION ContactOutput evaluate(const ContactInput& in, double dt) const {
    const SpringDashpot law{k_n, eta_n, k_t, eta_t, mu, frictional()};
    ContactOutput out = law.template evaluate<Tangential>(in, contact_geometry(in), dt);
    // the springs' energies, of the selected values (+0 when separated)
    out.elastic_normal = 0.5 * k_n * out.xi * out.xi;
    out.elastic_tangential = 0.5 * k_t * (out.sx * out.sx + out.sy * out.sy);
    return out;
  }
};

// What a scene models, fixed for a run and known at compile time, so that the kernels carry only
// that (ContactModel::visit picks it from the deck): Friction = false (mu = 0, or no tangential
// spring and dashpot) leaves the law's tangential part out, and the kernels read and write no
// springs and sum no torques; Torques = false (contact.rotation = false: the spins never move)
// sums no torques. Where the physics is the same the bits are (tests/physics/test_scene_cuts.cpp);
// the torques of a scene without rotation stay 0.
template <class L, bool Friction, bool Torques>
struct Modelled {
  L law;
  KOKKOS_INLINE_FUNCTION bool frictional() const { return Friction & law.frictional(); }
  KOKKOS_INLINE_FUNCTION double reach(double ri, double rj) const { return law.reach(ri, rj); }
  KOKKOS_INLINE_FUNCTION ContactOutput evaluate(const ContactInput& in, double dt) const {
    return law.template evaluate<Friction>(in, dt);
  }
};
// What the kernels keep for a law: springs and torques (all, for a law not wrapped).
template <class Law>
struct Models {
  static constexpr bool springs = true, torques = true;
};
template <class L, bool Friction, bool Torques>
struct Models<Modelled<L, Friction, Torques>> {
  static constexpr bool springs = Friction, torques = Friction && Torques;
};

}  // namespace sheardem
