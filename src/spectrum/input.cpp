#include "spectrum/input.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "io/snapshot.hpp"
#include "system/box.hpp"

namespace sheardem::spectrum {

namespace {
[[noreturn]] void bad(const std::string& path, long line, const std::string& what) {
  throw std::runtime_error(path + ":" + std::to_string(line) + ": " + what);
}

double to_double(const std::string& path, long line, const std::string& t) {
  std::size_t pos = 0;
  double v = 0;
  try {
    v = std::stod(t, &pos);
  } catch (const std::exception&) {
    bad(path, line, "expected a number, got '" + t + "'");
  }
  if (pos != t.size() || !std::isfinite(v)) bad(path, line, "expected a finite number, got '" + t + "'");
  return v;
}

// A whole number in [-2^63, 2^63) written as digits (LAMMPS writes counts and timesteps so).
std::int64_t to_int64(const std::string& path, long line, const std::string& t, const char* what) {
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(t.c_str(), &end, 10);
  if (t.empty() || end != t.c_str() + t.size() || errno == ERANGE)
    bad(path, line, std::string("expected a whole number for ") + what + ", got '" + t +
                        "' (allowed: -9223372036854775808 to 9223372036854775807)");
  return v;
}

// A frame holds x, y, vx, vy; Frame::size() is an int.
constexpr std::int64_t kMaxAtoms = 2147483647;
constexpr double kBytesPerAtom = 4 * sizeof(double);

double physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? double(pages) * double(page) : 0.0;
}

void wrap_frame(Frame& f) {
  Box b;
  b.L = f.L;
  b.offset = f.offset;
  for (int i = 0; i < f.size(); ++i) b.wrap(f.x[i], f.y[i]);
}
}  // namespace

bool is_hdf5(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  return in.gcount() == 8 && std::string(sig, 8) == std::string("\x89HDF\r\n\x1a\n", 8);
}

std::vector<Frame> read_lammps_dump(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::error_code ec;
  const auto file_size = std::filesystem::file_size(path, ec);
  const bool sized = !ec && std::filesystem::is_regular_file(path, ec) && !ec;
  const double memory = physical_memory_bytes();
  std::vector<Frame> frames;
  double frames_bytes = 0;  // what the frames read so far hold
  std::string line;
  long ln = 0;
  auto next = [&](const char* what) {
    if (!std::getline(in, line)) bad(path, ln, std::string("unexpected end of file, expected ") + what);
    ++ln;
    return line;
  };
  auto first_word = [&](const char* what) {
    std::istringstream s(next(what));
    std::string t;
    s >> t;
    return t;
  };
  while (std::getline(in, line)) {
    ++ln;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (line.rfind("ITEM: TIMESTEP", 0) != 0) bad(path, ln, "expected 'ITEM: TIMESTEP'");
    Frame f;
    const std::string step = first_word("a timestep");
    f.step = to_int64(path, ln, step, "the timestep");
    if (next("ITEM: NUMBER OF ATOMS").rfind("ITEM: NUMBER OF ATOMS", 0) != 0) bad(path, ln, "expected 'ITEM: NUMBER OF ATOMS'");
    const std::string count = first_word("the number of atoms");
    const long count_line = ln;
    const std::int64_t n = to_int64(path, ln, count, "the number of atoms");
    if (n < 1 || n > kMaxAtoms)
      bad(path, ln, "ITEM: NUMBER OF ATOMS " + count + " (allowed: 1 to " + std::to_string(kMaxAtoms) + ")");
    const std::string box = next("ITEM: BOX BOUNDS");
    if (box.rfind("ITEM: BOX BOUNDS", 0) != 0) bad(path, ln, "expected 'ITEM: BOX BOUNDS'");
    const bool tilted = box.find("xy") != std::string::npos;
    double lo[3], hi[3], tilt[3] = {0, 0, 0};
    for (int d = 0; d < 3; ++d) {
      std::istringstream s(next("a box line"));
      std::string a, b, c;
      s >> a >> b;
      lo[d] = to_double(path, ln, a);
      hi[d] = to_double(path, ln, b);
      if (tilted) {
        if (!(s >> c)) bad(path, ln, "the triclinic box line needs a tilt factor");
        tilt[d] = to_double(path, ln, c);
      }
    }
    const double xy = tilt[0];
    if (tilt[1] != 0 || tilt[2] != 0) bad(path, ln, "xz and yz tilts must be 0 (2D)");
    // bounds -> box: xlo_bound = xlo + min(0, xy), xhi_bound = xhi + max(0, xy) (xz = 0)
    const double xlo = lo[0] - std::min(0.0, xy), xhi = hi[0] - std::max(0.0, xy);
    const double Lx = xhi - xlo, Ly = hi[1] - lo[1];
    if (!(Lx > 0) || !std::isfinite(Lx) || std::fabs(Lx - Ly) > 1e-9 * Lx)
      bad(path, ln, "the box must be square in x and y (Lx = " + std::to_string(Lx) + ", Ly = " + std::to_string(Ly) + ")");
    f.L = Lx;
    f.offset = std::fmod(xy, Lx);
    if (f.offset < 0) f.offset += Lx;
    if (f.offset >= Lx) f.offset -= Lx;  // a tiny negative tilt rounds to L
    std::istringstream h(next("ITEM: ATOMS"));
    std::string word;
    h >> word >> word;
    if (word != "ATOMS:" && word != "ATOMS") bad(path, ln, "expected 'ITEM: ATOMS ...'");
    std::map<std::string, int> col;
    int ncol = 0;
    for (; h >> word; ++ncol)
      if (!col.emplace(word, ncol).second) bad(path, ln, "the column '" + word + "' appears twice in 'ITEM: ATOMS'");
    std::string xn = "x", yn = "y";
    bool scaled = false;
    if (!col.count("x") || !col.count("y")) {
      if (col.count("xu") && col.count("yu")) {
        xn = "xu";
        yn = "yu";
      } else if (col.count("xs") && col.count("ys")) {
        xn = "xs";
        yn = "ys";
        scaled = true;
      } else {
        bad(path, ln, "the dump needs columns x y (or xu yu, xs ys)");
      }
    }
    for (const char* c : {"vx", "vy"})
      if (!col.count(c)) bad(path, ln, std::string("the dump needs a column ") + c);
    // Before anything is allocated: the declared count must fit in the rest of the file (an atom
    // line is at least ncol one-character words and their separators) and in memory.
    if (sized) {
      const auto at = in.tellg();
      const double left = at < 0 ? double(file_size) : double(file_size) - double(at);
      const double fit = std::floor((left + 1) / (2.0 * ncol));
      if (double(n) > fit)
        bad(path, count_line,
            fmt::format("ITEM: NUMBER OF ATOMS {} does not fit in the file: the {:.0f} bytes after line {} hold at "
                        "most {:.0f} atom lines of {} columns (allowed: 1 to {:.0f})",
                        count, left, ln, fit, ncol, std::max(fit, 1.0)));
    }
    const double need = frames_bytes + kBytesPerAtom * double(n);
    if (memory > 0 && need > memory)
      bad(path, count_line,
          fmt::format("ITEM: NUMBER OF ATOMS {} needs {:.3g} GB with the frames before it, more than this "
                      "machine's {:.3g} GB (allowed: 1 to {:.0f})",
                      count, need * 1e-9, memory * 1e-9,
                      std::max(1.0, std::floor((memory - frames_bytes) / kBytesPerAtom))));
    frames_bytes = need;
    const int cx = col[xn], cy = col[yn], cvx = col["vx"], cvy = col["vy"];
    f.x.resize(n);
    f.y.resize(n);
    f.vx.resize(n);
    f.vy.resize(n);
    Box b;
    b.L = f.L;
    b.offset = f.offset;
    std::vector<std::string> t(ncol);
    for (std::int64_t i = 0; i < n; ++i) {
      std::istringstream s(next("an atom line"));
      for (int c = 0; c < ncol; ++c)
        if (!(s >> t[c])) bad(path, ln, "an atom line has fewer than " + std::to_string(ncol) + " columns");
      double x = to_double(path, ln, t[cx]), y = to_double(path, ln, t[cy]);
      if (scaled) {
        x = xlo + x * Lx + y * xy;
        y = lo[1] + y * Ly;
      }
      x -= xlo;
      y -= lo[1];
      b.wrap(x, y);
      if (!(x >= 0 && x < f.L && y >= 0 && y < f.L))
        bad(path, ln, fmt::format("the atom at ({}, {}) cannot be wrapped into the box of side {} (too far out)",
                                  t[cx], t[cy], f.L));
      f.x[i] = x;
      f.y[i] = y;
      f.vx[i] = to_double(path, ln, t[cvx]);
      f.vy[i] = to_double(path, ln, t[cvy]);
    }
    f.source = path + ": timestep " + std::to_string(f.step);
    frames.push_back(std::move(f));
  }
  if (frames.empty()) throw std::runtime_error(path + ": no frames in the dump");
  return frames;
}

void remove_mean_flow(Frame& f, std::optional<double> rate) {
  const int n = f.size();
  double sy = 0, syy = 0, sv = 0, syv = 0, svy = 0;
  for (int i = 0; i < n; ++i) {
    sy += f.y[i];
    syy += f.y[i] * f.y[i];
    sv += f.vx[i];
    syv += f.y[i] * f.vx[i];
    svy += f.vy[i];
  }
  const double my = sy / n, mv = sv / n;
  double g = 0;
  if (rate) {
    g = *rate;
  } else {
    const double var = syy / n - my * my;
    g = var > 0 ? (syv / n - my * mv) / var : 0.0;
  }
  const double a = mv - g * my;
  for (int i = 0; i < n; ++i) {
    f.vx[i] -= a + g * f.y[i];
    f.vy[i] -= svy / n;
  }
  f.rate = g;
  f.mean_vx = a;
  f.mean_vy = svy / n;
}

Frame read_sheardem_snapshot(const std::string& path) {
  const io::Snapshot s = io::read_snapshot(path);
  Frame f;
  f.source = path;
  f.step = s.step;
  f.strain = s.strain;
  f.L = s.box_length;
  f.offset = s.le_offset;
  f.x = s.x;
  f.y = s.y;
  f.vx = s.vx;
  f.vy = s.vy;
  if (f.x.empty()) throw std::runtime_error(path + ": the snapshot has no particles");
  wrap_frame(f);
  return f;
}

}  // namespace sheardem::spectrum
