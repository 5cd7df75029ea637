// End-to-end tests of the sheardem executable: where it is, shell command lines with their
// output captured, small text helpers.
#pragma once
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace sheardem::test {

// The sheardem executable: $SHEARDEM_EXE, else <build>/bin/sheardem next to <build>/tests/<this test>.
inline std::string sheardem_exe() {
  if (const char* e = std::getenv("SHEARDEM_EXE")) return e;
  namespace fs = std::filesystem;
  return (fs::canonical("/proc/self/exe").parent_path().parent_path() / "bin" / "sheardem").string();
}

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

struct Result {
  int status;  // exit status; -1 when killed by a signal
  std::string output;
};

// Runs a shell command line in `dir`'s name space, stdout and stderr into <dir>/cmd.out.
inline Result shell(const std::filesystem::path& dir, const std::string& cmd) {
  const std::filesystem::path log = dir / "cmd.out";
  const std::string line = cmd + " > '" + log.string() + "' 2>&1";
  const int rc = std::system(line.c_str());
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, read_text(log)};
}

// 'S' for the shell. Appended, not `"'" + s`: g++ 12 warns -Wrestrict on a literal + a temporary
// string under C++20 (a false positive, an error with -Werror).
inline std::string quoted(const std::string& s) {
  std::string q = "'";
  q += s;
  q += '\'';
  return q;
}

// `sheardem ARGS`.
inline Result cli(const std::filesystem::path& dir, const std::string& args) {
  return shell(dir, quoted(sheardem_exe()) + " " + args);
}

}  // namespace sheardem::test
