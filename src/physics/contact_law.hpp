// The contact law of the paper (Sec. II): linear spring-dashpot normal and tangential forces,
// Coulomb slip. A small value type: the force kernel calls evaluate() once per pair (in the slot of
// its owner, kernels/neighbor_list.hpp), and a test can call it alone on two disks.
//
// Tangential rule (the same as LAMMPS gran/hooke/history, so the peer comparison is like for like,
// except at the first step of a sliding contact, see (4)):
//  (1) the spring s is the accumulated tangential displacement of the contact points,
//      s += v_t dt, with v_t the tangential relative velocity of the contact points (spins and the
//      mean-flow difference rate * dy e_x included);
//  (2) s is projected onto the current tangent plane (its normal part removed);
//  (3) trial force f_t = -k_t s - eta_t v_t;
//  (4) if |f_t| > mu |f_n|: f_t is scaled to magnitude mu |f_n| and the spring is reset to the value
//      that spring + dashpot would need to give exactly that force: s = -(f_t + eta_t v_t) / k_t.
//      (LAMMPS sets f_t = 0 when the spring is still zero; we cap instead, so no step of a contact
//      is frictionless.)
//  (5) when the pair separates the spring is cleared; its elastic energy counts as dissipated.
// f_n = k_n xi - eta_n v_n may turn attractive at the end of a collision (as in the paper and
// LAMMPS without limit_damping); the Coulomb cap uses |f_n|.
#pragma once
#include "core/kokkos_compat.hpp"

namespace sheardem {

struct ContactInput {
  double dx, dy;        // r_i - r_j (minimum image)
  double ri, rj;        // radii
  double dvx, dvy;      // u_i - u_j, full velocities (mean flow included)
  double wi, wj;        // spins
  double sx, sy;        // spring before this step (in the stored frame)
};

struct ContactOutput {
  bool touching;
  bool sliding;
  double fx, fy;             // force on i
  double ti, tj;             // torques on i and on j (the same sign: tj = ti rj / ri)
  double sx, sy;             // spring after this step
  double fn;                 // normal force (signed, + = repulsive)
  double xi;                 // overlap
  double vn;                 // normal relative velocity
  double diss_normal;        // energy dissipated this step, by the normal dashpot
  double diss_tangential;    // by the tangential dashpot and sliding (sliding included)
  double diss_sliding;       // of which on a sliding step (the whole tangential part then)
};

struct ContactLaw {
  double k_n = 0, eta_n = 0, k_t = 0, eta_t = 0, mu = 0;

  KOKKOS_INLINE_FUNCTION bool frictional() const { return mu > 0.0 && (k_t > 0.0 || eta_t > 0.0); }

  KOKKOS_INLINE_FUNCTION ContactOutput evaluate(const ContactInput& in, double dt) const {
    ContactOutput out;  // every field is set on each path (no zero-fill of the whole struct)
    const double rsum = in.ri + in.rj;
    const double r2 = in.dx * in.dx + in.dy * in.dy;
    if (r2 >= rsum * rsum) {
      // separated: the spring is cleared, its energy is lost
      out.touching = out.sliding = false;
      out.fx = out.fy = out.ti = out.tj = out.sx = out.sy = out.fn = out.xi = out.vn = 0.0;
      out.diss_normal = out.diss_sliding = 0.0;
      out.diss_tangential = 0.5 * k_t * (in.sx * in.sx + in.sy * in.sy);
      return out;
    }
    out.touching = true;
    out.sliding = false;
    const double r = kmath::sqrt(r2);
    const double inv_r = 1.0 / r;
    const double nx = in.dx * inv_r, ny = in.dy * inv_r;  // from j to i
    out.xi = rsum - r;
    // velocity of i's contact point relative to j's: dv - (ri wi + rj wj) t, t = z x n
    const double wsum = in.ri * in.wi + in.rj * in.wj;
    const double vcx = in.dvx + wsum * ny;
    const double vcy = in.dvy - wsum * nx;
    out.vn = in.dvx * nx + in.dvy * ny;
    out.fn = k_n * out.xi - eta_n * out.vn;
    out.diss_normal = eta_n * out.vn * out.vn * dt;
    double fx = out.fn * nx, fy = out.fn * ny;
    out.sx = out.sy = out.ti = out.tj = out.diss_tangential = out.diss_sliding = 0.0;
    if (frictional()) {
      const double vcn = vcx * nx + vcy * ny;
      const double vtx = vcx - vcn * nx, vty = vcy - vcn * ny;
      double sx = in.sx + vtx * dt, sy = in.sy + vty * dt;
      const double sn = sx * nx + sy * ny;
      sx -= sn * nx;
      sy -= sn * ny;
      const double e_old = 0.5 * k_t * (in.sx * in.sx + in.sy * in.sy);
      double ftx = -k_t * sx - eta_t * vtx, fty = -k_t * sy - eta_t * vty;
      const double ft2 = ftx * ftx + fty * fty;
      const double cap = mu * kmath::fabs(out.fn);
      if (ft2 > cap * cap) {
        const double scale = cap / kmath::sqrt(ft2);
        ftx *= scale;
        fty *= scale;
        if (k_t > 0.0) {
          sx = -(ftx + eta_t * vtx) / k_t;
          sy = -(fty + eta_t * vty) / k_t;
        }
        out.sliding = true;
      }
      // work done on the contact by the relative motion minus the change of spring energy
      out.diss_tangential = -(ftx * vtx + fty * vty) * dt - (0.5 * k_t * (sx * sx + sy * sy) - e_old);
      if (out.sliding) out.diss_sliding = out.diss_tangential;
      out.sx = sx;
      out.sy = sy;
      fx += ftx;
      fy += fty;
      // torque on i from f_t at its contact point -ri n: (-ri n) x f_t
      const double nxft = nx * fty - ny * ftx;
      out.ti = -in.ri * nxft;
      out.tj = -in.rj * nxft;  // (rj n) x (-f_t) at j's contact point
    }
    out.fx = fx;
    out.fy = fy;
    return out;
  }
};

}  // namespace sheardem
