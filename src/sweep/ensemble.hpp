// The seed ensemble of one sweep point: the spectrum.h5 files of its seeds combined into one file
// of the same layout (docs/spectrum.md, format "sheardem-spectrum"), so every spectrum reader
// reads it. Host code, no Kokkos.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace sheardem::sweep {

// Writes `out_path` (atomically) from the seed files, one per seed:
//   - every dataset X that has a sibling X_se (map/E, shells/E, shells/anisotropy,
//     anisotropy_index, axes/..., shells/harmonic_*): the mean of X over the seeds;
//   - every X_se: the larger of the standard error over seeds of X, sample std (n - 1) /
//     sqrt(n_seeds), and the seeds' own X_se propagated to the mean, sqrt(sum X_se^2) / n_seeds
//     (a few seeds can agree by chance far closer than their runs' errors allow); with one seed,
//     that seed's X and X_se unchanged;
//   - /samples/*: the seeds' samples one after the other, plus /samples/seed (int64);
//   - any other dataset: copied when equal in every seed (the k grids), else its mean
//     (grid/ky_shift_mean).
// Attributes of groups and datasets (/anisotropy: method, knot_spacing, ...) are the first seed's.
// Root attributes are the first seed's with n_samples = the sum, error_estimate = the largest,
// source = a comment line naming the ensemble followed by the first seed's source, and in
// addition n_seeds (int64), seeds ("1,2,3") and ensemble = "seeds". Throws std::runtime_error
// naming the file when a seed file is not a spectrum, or when the seeds' grids, N, L, mass,
// method or strain window differ.
void write_seed_ensemble(const std::vector<std::string>& seed_files, const std::vector<std::uint64_t>& seeds,
                         const std::string& out_path);

}  // namespace sheardem::sweep
