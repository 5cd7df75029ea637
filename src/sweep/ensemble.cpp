#include "sweep/ensemble.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <stdexcept>
#include <utility>

#include "core/stats.hpp"
#include "io/atomic_write.hpp"
#include "io/hdf5_file.hpp"

namespace sheardem::sweep {

namespace {

struct Dataset {
  std::vector<hsize_t> shape;
  bool integer = false;  // int64 (grid/index) rather than float64
  std::vector<double> d;
  std::vector<std::int64_t> i;
};

struct Attr {
  io::AttrKind kind = io::AttrKind::other;
  double d = 0;
  std::int64_t i = 0;
  std::string s;
};

// One spectrum file in memory (a few hundred kB at grid 256).
struct SpectrumFile {
  std::string path;
  std::map<std::string, Dataset> datasets;          // by absolute name
  std::vector<std::pair<std::string, Attr>> attrs;  // root attributes, in the file's order
  // attributes of the other groups and datasets (/anisotropy: method, knot_spacing, converged, ...)
  std::map<std::string, std::vector<std::pair<std::string, Attr>>> object_attrs;
  const Attr* attr(const std::string& name) const {
    for (const auto& [n, a] : attrs)
      if (n == name) return &a;
    return nullptr;
  }
};

bool is_group(const io::H5File& f, const std::string& object) {
  try {
    static_cast<void>(f.children(object));
    return true;
  } catch (const std::runtime_error&) {
    return false;  // a dataset
  }
}

Dataset read_dataset(const io::H5File& f, const std::string& name) {
  Dataset d;
  d.shape = f.shape(name);
  if (d.shape.size() != 1 && d.shape.size() != 2)
    throw std::runtime_error(fmt::format("{}: {}: rank {} (a spectrum file has rank 1 and 2 only)", f.path(), name,
                                         d.shape.size()));
  const bool two = d.shape.size() == 2;
  try {
    d.d = two ? f.read_2d<double>(name, d.shape[0], d.shape[1]) : f.read_1d<double>(name);
  } catch (const std::runtime_error&) {
    d.integer = true;  // the one int64 dataset of the layout, grid/index
    d.i = two ? f.read_2d<std::int64_t>(name, d.shape[0], d.shape[1]) : f.read_1d<std::int64_t>(name);
  }
  return d;
}

std::vector<std::pair<std::string, Attr>> read_attrs(const io::H5File& f, const std::string& object) {
  std::vector<std::pair<std::string, Attr>> out;
  for (const auto& name : f.attr_names(object)) {
    Attr a;
    a.kind = f.attr_kind(object, name);
    if (a.kind == io::AttrKind::floating) a.d = f.read_attr<double>(object, name);
    else if (a.kind == io::AttrKind::integer) a.i = f.read_attr<std::int64_t>(object, name);
    else if (a.kind == io::AttrKind::string) a.s = f.read_string_attr(object, name);
    else continue;
    out.emplace_back(name, std::move(a));
  }
  return out;
}

SpectrumFile read_spectrum(const std::string& path) {
  SpectrumFile s;
  s.path = path;
  const io::H5File f = io::H5File::open_read(path);
  if (!f.has_attr("/", "format") || f.read_string_attr("/", "format") != "sheardem-spectrum")
    throw std::runtime_error(path + ": not a sheardem spectrum file (format != \"sheardem-spectrum\")");
  const auto version = f.read_attr<std::int64_t>("/", "format_version");
  if (version != 2)
    throw std::runtime_error(fmt::format("{}: spectrum format_version {}, this sheardem reads 2 (re-run the point, "
                                         "or sheardem spectrum on its snapshots)", path, version));
  s.attrs = read_attrs(f, "/");
  // every dataset at any depth (/anisotropy/bands/<name>/A) with the attributes of every object
  std::function<void(const std::string&)> walk = [&](const std::string& group) {
    for (const auto& child : f.children(group)) {
      const std::string name = (group == "/" ? "" : group) + "/" + child;
      if (name == "/blocks") continue;  // per-run block maps: their number differs between seeds
      if (auto a = read_attrs(f, name); !a.empty()) s.object_attrs[name] = std::move(a);
      if (is_group(f, name)) walk(name);
      else s.datasets[name] = read_dataset(f, name);
    }
  };
  walk("/");
  return s;
}

void write_attr(io::H5File& f, const std::string& object, const std::string& name, const Attr& a) {
  if (a.kind == io::AttrKind::floating) f.write_attr(object, name, a.d);
  else if (a.kind == io::AttrKind::integer) f.write_attr(object, name, a.i);
  else f.write_attr(object, name, a.s);
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

std::string show(const Attr& a) {
  if (a.kind == io::AttrKind::floating) return fmt::format("{}", a.d);
  if (a.kind == io::AttrKind::integer) return fmt::format("{}", a.i);
  return a.s;
}

// The seeds of one point must sample the same k grid of the same system the same way.
void check_compatible(const SpectrumFile& ref, const SpectrumFile& s) {
  for (const char* name : {"n_particles", "box_length", "mass", "grid", "method", "strain_min", "strain_max", "field"}) {
    const Attr *a = ref.attr(name), *b = s.attr(name);
    if ((a == nullptr) != (b == nullptr) || (a && show(*a) != show(*b)))
      throw std::runtime_error(fmt::format("{}: {} = {} differs from {} = {} in {}: the seeds of one point must share "
                                           "N, L, mass, grid, method and strain window",
                                           s.path, name, b ? show(*b) : "(none)", name, a ? show(*a) : "(none)",
                                           ref.path));
  }
  for (const auto& [name, d] : ref.datasets) {
    const auto it = s.datasets.find(name);
    if (it == s.datasets.end()) throw std::runtime_error(fmt::format("{}: {}: missing (present in {})", s.path, name, ref.path));
    const bool samples = name.rfind("/samples/", 0) == 0;
    if (it->second.integer != d.integer || it->second.shape.size() != d.shape.size() ||
        (!samples && it->second.shape != d.shape))
      throw std::runtime_error(fmt::format("{}: {}: shape or type differs from {}", s.path, name, ref.path));
  }
}

void write_dataset(io::H5File& f, const std::string& name, const Dataset& d) {
  if (d.shape.size() == 2) {
    if (d.integer) f.write_2d(name, d.i, d.shape[0], d.shape[1]);
    else f.write_2d(name, d.d, d.shape[0], d.shape[1]);
  } else {
    if (d.integer) f.write_1d(name, d.i);
    else f.write_1d(name, d.d);
  }
}

// Mean and standard error over seeds of the float64 dataset `name` (core/stats.hpp's RunningStats,
// var with n - 1).
RunningStats over_seeds(const std::vector<SpectrumFile>& files, const std::string& name) {
  RunningStats st;
  for (const auto& s : files) st.add(s.datasets.at(name).d);
  return st;
}

// The ensemble's dataset `name` (docs/output-format.md "Sweeps"; ensemble.hpp says which rule when).
Dataset combine_dataset(const std::vector<SpectrumFile>& files, const std::string& name, const Dataset& d) {
  const SpectrumFile& ref = files.front();
  const std::size_t n = files.size();
  const bool has_se = ref.datasets.count(name + "_se") > 0;
  const std::string base = ends_with(name, "_se") ? name.substr(0, name.size() - 3) : "";
  Dataset r = d;
  if (name.rfind("/samples/", 0) == 0) {
    r.d.clear();
    r.i.clear();
    for (const auto& s : files) {
      const Dataset& x = s.datasets.at(name);
      r.d.insert(r.d.end(), x.d.begin(), x.d.end());
      r.i.insert(r.i.end(), x.i.begin(), x.i.end());
    }
    r.shape[0] = d.integer ? r.i.size() : r.d.size();
    if (r.shape.size() == 2 && r.shape[1] > 0) r.shape[0] /= r.shape[1];
  } else if (n == 1 || d.integer) {
    // one seed: its values and SEs; integers (grid/index) are equal in every seed (checked below)
    for (const auto& s : files)
      if (s.datasets.at(name).i != d.i)
        throw std::runtime_error(fmt::format("{}: {}: differs from {}", s.path, name, ref.path));
  } else if (!base.empty() && ref.datasets.count(base) > 0 && !ref.datasets.at(base).integer) {
    // the larger of the scatter over seeds and the seeds' own errors propagated to their mean
    // (seed_ensemble_se: two close seeds must not make a "300 sigma")
    r.d = over_seeds(files, base).standard_error();
    for (std::size_t k = 0; k < r.d.size(); ++k) {
      double within = 0;
      for (const auto& f : files) within += f.datasets.at(name).d[k] * f.datasets.at(name).d[k];
      r.d[k] = seed_ensemble_se(r.d[k], within, n);
    }
  } else if (has_se) {
    r.d = over_seeds(files, name).mean();
  } else {
    const bool equal = std::all_of(files.begin(), files.end(), [&](const SpectrumFile& s) {
      return s.datasets.at(name).d == d.d;
    });
    if (!equal) r.d = over_seeds(files, name).mean();  // grid/ky_shift_mean; the k grids are equal
  }
  return r;
}

// /samples/seed: the seed of every sample, when the seed files do not have one already.
Dataset sample_seeds(const std::vector<SpectrumFile>& files, const std::vector<std::uint64_t>& seeds) {
  Dataset sd;
  for (std::size_t k = 0; k < files.size(); ++k) {
    const auto it = files[k].datasets.find("/samples/strain");
    const std::size_t count = it == files[k].datasets.end() ? 0 : it->second.d.size();
    sd.i.insert(sd.i.end(), count, std::int64_t(seeds[k]));
  }
  sd.integer = true;
  sd.shape = {sd.i.size()};
  return sd;
}

// The root attributes of the first seed (n_samples summed, error_estimate the largest), the
// ensemble's own, the datasets, the first seed's object attributes.
void write_ensemble_file(const std::string& out_path, const std::vector<SpectrumFile>& files,
                         const std::vector<std::uint64_t>& seeds, const std::map<std::string, Dataset>& out) {
  const SpectrumFile& ref = files.front();
  const std::size_t n = files.size();
  std::int64_t n_samples = 0;
  double error_estimate = -1;
  bool have_error = false;
  for (const auto& s : files) {
    if (const Attr* a = s.attr("n_samples")) n_samples += a->i;
    if (const Attr* a = s.attr("error_estimate")) {
      error_estimate = have_error ? std::max(error_estimate, a->d) : a->d;
      have_error = true;
    }
  }
  const std::string seed_list = fmt::format("{}", fmt::join(seeds, ","));
  io::write_hdf5_atomically(out_path, [&](io::H5File& f) {
    for (const auto& [name, a0] : ref.attrs) {
      Attr a = a0;
      if (name == "n_samples") a.i = n_samples;
      if (name == "error_estimate") a.d = error_estimate;
      if (name == "source")
        a.s = fmt::format("# sheardem sweep: ensemble over seeds {} ({} files); the deck of seed {} follows\n{}",
                          seed_list, n, seeds.front(), a.s);
      write_attr(f, "/", name, a);
    }
    f.write_attr("/", "n_seeds", std::int64_t(n));
    f.write_attr("/", "seeds", seed_list);
    f.write_attr("/", "ensemble", "seeds");
    for (const auto& [name, d] : out) write_dataset(f, name, d);
    for (const auto& [object, attrs] : ref.object_attrs)  // the first seed's, as at the root
      if (f.exists(object))
        for (const auto& [name, a] : attrs) write_attr(f, object, name, a);
  });
}

}  // namespace

void write_seed_ensemble(const std::vector<std::string>& seed_files, const std::vector<std::uint64_t>& seeds,
                         const std::string& out_path) {
  if (seed_files.empty() || seed_files.size() != seeds.size())
    throw std::invalid_argument("write_seed_ensemble: one spectrum file per seed, at least one");
  std::vector<SpectrumFile> files;
  for (const auto& path : seed_files) files.push_back(read_spectrum(path));
  const SpectrumFile& ref = files.front();
  for (const auto& s : files) check_compatible(ref, s);
  std::map<std::string, Dataset> out;
  for (const auto& [name, d] : ref.datasets) out[name] = combine_dataset(files, name, d);
  if (ref.datasets.count("/samples/seed") == 0) out["/samples/seed"] = sample_seeds(files, seeds);
  write_ensemble_file(out_path, files, seeds, out);
}

}  // namespace sheardem::sweep
