// The files of one run's folder and how a start writes them, shared by the local scheduler
// (runner.cpp), the bookkeeping (session.cpp) and in-process starts (run_folder.cpp): internal to
// src/sweep/, host code, no Kokkos.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "sweep/runner.hpp"

namespace sheardem::sweep {

bool exists(const std::string& path);
std::string read_file(const std::string& path);  // "" when unreadable
std::string run_deck_path(const Run& r);         // <dir>/sweep_point.toml
// `<exe> run <dir>/sweep_point.toml --out <dir> --quiet [--restart]`
std::vector<std::string> child_args(const Options& o, const Run& r, bool restart);
// What every start of a run does, as a child or in-process: its folder, its deck file, and its
// run.log opened for appending with the `# sheardem sweep` header line. Returns the log's fd.
int prepare_run(const Options& o, const Run& r, const std::vector<std::string>& args, int threads,
                const std::string& how);
// The last `n` non-empty lines of a log, indented, for a failure message.
std::string log_tail(const std::string& path, std::size_t n);
bool point_complete(const Plan& plan, std::size_t point);  // every seed has run.complete
std::string plural(int n, const char* word);               // "1 run", "2 runs"

}  // namespace sheardem::sweep
