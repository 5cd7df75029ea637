// What the reader fuzzers share: the contract, the mode switch, a scratch directory, and (for the
// HDF5 readers) a file model that a recipe of mutations edits before it is written.
//
// Contract: a reader returns, or throws io::FileError (the dump parser: std::runtime_error
// "<file>:<line>: ..." or "<file>: ..."). Any other exception, a crash, a sanitizer report or a
// timeout is a finding, and so is a returned object that breaks an invariant every valid file
// keeps (each target lists its invariants). A finding calls abort(), so libFuzzer keeps the input.
//
// SHEARDEM_FUZZ_MODE=report (default: strict) turns the two kinds of finding that are known while
// the readers are being hardened (another exception type, an invalid return) into a line on stderr,
// printed once per kind, and a count at exit; crashes and sanitizer reports stay fatal.
#pragma once
#include <cxxabi.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <mutex>
#include <string>
#include <typeinfo>

namespace sheardem::fuzz {

inline bool report_mode() {
  static const bool report = [] {
    const char* m = std::getenv("SHEARDEM_FUZZ_MODE");
    return m && std::string(m) == "report";
  }();
  return report;
}

// Counts of the findings seen in report mode, by kind, printed when the fuzzer exits.
inline std::map<std::string, long>& finding_counts() {
  static std::map<std::string, long> counts;
  static std::once_flag once;
  std::call_once(once, [] {
    std::atexit([] {
      for (const auto& [kind, n] : finding_counts())
        std::fprintf(stderr, "fuzz: report: %ld inputs: %s\n", n, kind.c_str());
    });
  });
  return counts;
}

// A finding: abort in strict mode; in report mode say it once per kind and count it.
inline void finding(const std::string& kind, const std::string& detail) {
  if (!report_mode()) {
    std::fprintf(stderr, "fuzz: FINDING: %s\n  %s\n", kind.c_str(), detail.c_str());
    std::abort();
  }
  if (finding_counts()[kind]++ == 0)
    std::fprintf(stderr, "fuzz: report: new finding: %s\n  %s\n", kind.c_str(), detail.c_str());
}

// The harness itself is wrong (a valid file refused, a model that cannot be loaded): always fatal.
[[noreturn]] inline void harness_error(const std::string& what) {
  std::fprintf(stderr, "fuzz: HARNESS ERROR: %s\n", what.c_str());
  std::abort();
}

// The dynamic type of an exception, demangled ("std::out_of_range").
inline std::string exception_type(const std::exception& e) {
  int status = 0;
  char* name = abi::__cxa_demangle(typeid(e).name(), nullptr, nullptr, &status);
  std::string out = status == 0 && name ? name : typeid(e).name();
  std::free(name);
  return out;
}

// One scratch directory per process, under $TMPDIR or /tmp, removed at exit.
inline const std::string& scratch_dir() {
  static const std::string dir = [] {
    const char* t = std::getenv("TMPDIR");
    std::string pattern = std::string(t && *t ? t : "/tmp") + "/sheardem-fuzz-XXXXXX";
    if (!mkdtemp(pattern.data())) harness_error("cannot create a scratch directory " + pattern);
    static std::string keep = pattern;
    std::atexit([] { std::system(("rm -rf '" + keep + "'").c_str()); });
    return pattern;
  }();
  return dir;
}

}  // namespace sheardem::fuzz
