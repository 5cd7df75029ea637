// The numbers the docs quote from committed JSON against that JSON, as test_deck_docs does for the
// deck keys: README's performance table and its reproduction numbers, docs/performance.md,
// docs/reproduction.md, docs/results.md and docs/theory.md hold them between generated markers,
// and tools/reproduction/tables.py --check (the one generator: tools/perf_table.py for the
// performance files) must find every one equal to its JSON. A copy of README with one number
// changed must fail the same check, so the check is not vacuous.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
const fs::path root = SHEARDEM_SOURCE_DIR;

std::string read(const fs::path& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

struct Result {
  int status = -1;
  std::string output;
};

// tables.py with these arguments, stdout and stderr together
Result tables(const std::string& args) {
  const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string cmd = python + " '" + (root / "tools/reproduction/tables.py").string() + "' " + args + " 2>&1";
  Result r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) r.output.append(buf, n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

// the text outside every generated table and number
std::string prose(const std::string& text) {
  static const std::regex generated(R"(<!--table:\w+-->[\s\S]*?<!--/table-->|<!--v [^>]*-->[\s\S]*?<!--/v-->)");
  return std::regex_replace(text, generated, "");
}

TEST(DocNumbers, EveryGeneratedNumberEqualsItsJson) {
  const Result r = tables("--check");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find(" 0 disagree"), std::string::npos) << r.output;
}

// README's speeds are generated: its table is the marked one, and no particle-steps/s (a number
// like 4.8e7) stands in its prose, where no check would see it go stale.
TEST(DocNumbers, ReadmeQuotesSpeedsOnlyFromTheJson) {
  const std::string readme = read(root / "README.md");
  ASSERT_NE(readme.find("<!--table:perf_readme-->"), std::string::npos);
  static const std::regex speed(R"(\b\d\.\d+e[5-9]\b)");
  const std::string text = prose(readme);
  std::smatch m;
  EXPECT_FALSE(std::regex_search(text, m, speed))
      << "README quotes " << m.str() << " outside a generated marker: generate it (tools/perf_table.py)";
}

TEST(DocNumbers, AWrongNumberInReadmeFails) {
  const std::string readme = read(root / "README.md");
  const std::string marker = "<!--table:perf_readme-->";
  const auto at = readme.find(marker);
  ASSERT_NE(at, std::string::npos);
  // the last ratio of README's generated table ("| 3.67-4.05 |"): one digit changed
  const auto end = readme.find("<!--/table-->", at);
  const auto digit = readme.find_last_of("0123456789", end);
  ASSERT_GT(digit, at);
  std::string wrong = readme;
  wrong[digit] = wrong[digit] == '9' ? '8' : char(wrong[digit] + 1);
  const fs::path dir = fs::temp_directory_path() / ("sheardem_doc_numbers_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path copy = dir / "README.md";
  std::ofstream(copy) << wrong;
  const Result r = tables("--check --doc '" + copy.string() + "'");
  fs::remove_all(dir);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("table perf_readme differs from the JSON"), std::string::npos) << r.output;
}

}  // namespace
