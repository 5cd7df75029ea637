// The per-particle field table: the one list of per-particle quantities. The System's Views, its
// allocation and reordering, the host copy, the snapshot and checkpoint structs with their HDF5
// writers and readers, and the test fixtures all derive from it, so a new per-particle quantity
// is one line here. No Kokkos in this header: the file layer (sheardem_io) uses it too.
#pragma once
#include <cstdint>
#include <type_traits>

namespace sheardem {

// Per-particle accumulators written by the force kernel (each pair adds its whole value to its
// owner, the lower index, so sums over particles are sums over pairs).
namespace tally {
// cumulative since the last flush (every step): the one home of the energy budget's tallies. The
// per-particle rows hold the gather force kernel's pairs (at their owner), the newton kernel's
// (per stripe, at the stripe's first particle: kernels/host/forces_newton.hpp) and the kicks'
// SLLOD work; their sum over the particles is the budget's.
enum Cumulative : int { shear_work = 0, diss_normal, diss_tangential, diss_sliding, n_cumulative };
// instantaneous, written on tally steps only
enum Instant : int {
  pxx = 0, pxy, pyx, pyy,     // contact virial sum r_a F_b (divide by L^2 for stress)
  elastic_normal, elastic_tangential,
  contacts, sliding,          // counts (as doubles; a pair counts 1 at its owner)
  n_instant
};
}  // namespace tally

// X(member, element type, components, R, C, S, I, snapshot dataset, snapshot column)
//   components  1: a View T*; more: a View T** of (n, components)
//   R reordered     moves with its particle when the particles are sorted (every per-particle
//                   quantity must: a field left out is scrambled)
//   C checkpointed  written to checkpoint.h5 /particles/<member> and read back on restart
//   S snapshot      written to snapshot_*.h5 /particles/<snapshot dataset>; a column >= 0 puts
//                   it in that column of an (n, 3) dataset (z = 0), -1 makes it a 1-D dataset;
//                   "position" is the XDMF geometry, every other dataset an XDMF attribute
//   I input         given by the caller of Simulation::set_particles (the initial state); the
//                   fields that are not are zeroed there and recomputed by the simulation
// Flags are the tokens 0 or 1 (the declarations below select members with them). Comments in
// this table must be /* */: a // comment would swallow the line continuation.
#define SHEARDEM_PARTICLE_FIELDS(X)                                                          \
  /*  member      type           components            R  C  S  I  snapshot            col */ \
  X(id,         std::uint64_t, 1,                    1, 1, 1, 1, "id",                 -1)  \
  /* global id, survives reordering */                                                       \
  X(species,    std::int32_t,  1,                    1, 1, 1, 1, "species",            -1)  \
  /* 0 small, 1 large */                                                                     \
  X(diameter,   double,        1,                    1, 1, 1, 1, "diameter",           -1)  \
  X(x,          double,        1,                    1, 1, 1, 1, "position",           0)   \
  X(y,          double,        1,                    1, 1, 1, 1, "position",           1)   \
  /* positions in [0, L) */                                                                  \
  X(vx,         double,        1,                    1, 1, 1, 1, "nonaffine_velocity", 0)   \
  X(vy,         double,        1,                    1, 1, 1, 1, "nonaffine_velocity", 1)   \
  /* nonaffine (peculiar) velocity c_i = u_i - rate * y_i e_x */                             \
  X(omega,      double,        1,                    1, 1, 1, 1, "spin",               -1)  \
  /* spin (absolute; the mean flow's is -rate/2) */                                          \
  X(fx,         double,        1,                    1, 1, 0, 0, "",                   -1)  \
  X(fy,         double,        1,                    1, 1, 0, 0, "",                   -1)  \
  X(torque,     double,        1,                    1, 1, 0, 0, "",                   -1)  \
  /* forces of the current step: checkpointed, the first half kick after a restart needs them */ \
  X(drx,        double,        1,                    1, 0, 0, 0, "",                   -1)  \
  X(dry,        double,        1,                    1, 0, 0, 0, "",                   -1)  \
  /* nonaffine displacement since the last neighbour rebuild */                              \
  X(cumulative, double,        tally::n_cumulative,  1, 0, 0, 0, "",                   -1)  \
  X(instant,    double,        tally::n_instant,     1, 0, 0, 0, "",                   -1)
  /* the tallies above, (n, tally::n_cumulative) and (n, tally::n_instant) */

// SHEARDEM_IF_FLAG(flag, text): text when flag is the token 1, nothing when 0.
#define SHEARDEM_IF_FLAG(flag, ...) SHEARDEM_IF_FLAG_##flag(__VA_ARGS__)
#define SHEARDEM_IF_FLAG_1(...) __VA_ARGS__
#define SHEARDEM_IF_FLAG_0(...)

namespace field {

// One descriptor type per field: its properties as constants and of(owner), the member of that
// name in any owner (System, io::Snapshot, io::Checkpoint); of() is a template, so it is only
// instantiated for owners that have the member.
#define SHEARDEM_FIELD_DESCRIPTOR(member, T, comps, R, C, S, I, snap, col) \
  struct member {                                                          \
    using element = T;                                                     \
    static constexpr const char* name = #member;                           \
    static constexpr int components = int(comps);                          \
    static constexpr bool reordered = R, checkpointed = C, snapshot = S;   \
    static constexpr bool input = I;                                       \
    static constexpr const char* snapshot_dataset = snap;                  \
    static constexpr int snapshot_column = col;                            \
    template <class Owner>                                                 \
    static auto& of(Owner& o) {                                            \
      return o.member;                                                     \
    }                                                                      \
  };
SHEARDEM_PARTICLE_FIELDS(SHEARDEM_FIELD_DESCRIPTOR)
#undef SHEARDEM_FIELD_DESCRIPTOR

template <class... F>
struct List {
  static constexpr int size = int(sizeof...(F));
  template <class Fn>
  static void each(Fn&& fn) {
    (fn(F{}), ...);
  }
};

#define SHEARDEM_FIELD_TYPE(member, ...) , member
// The table as a type list (the leading comma of the first entry is taken by a dummy).
template <class Dummy, class... F>
struct drop_first {
  using type = List<F...>;
};
using All = typename drop_first<void SHEARDEM_PARTICLE_FIELDS(SHEARDEM_FIELD_TYPE)>::type;
#undef SHEARDEM_FIELD_TYPE

}  // namespace field

// Calls fn(descriptor) for every field of the table, in table order (the order of the datasets
// in the files). Select with `if constexpr (decltype(f)::checkpointed)` and friends.
template <class Fn>
void for_each_field(Fn&& fn) {
  field::All::each(fn);
}

// The data type of a field's View: T* for one component, T** for several.
template <class F>
using field_data_t = std::conditional_t<F::components == 1, typename F::element*, typename F::element**>;

}  // namespace sheardem
