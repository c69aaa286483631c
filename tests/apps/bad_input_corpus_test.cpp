// The bad-input corpus (tests/data/bad/MANIFEST): every reproducer of a crash, hang, runaway
// allocation, destroyed file or unclear error found by the hardening work runs through the real
// `mloco` binary and must exit with its expected code, print its message fragment and finish within a
// few seconds (MLOCO_CORPUS_SECONDS overrides the bound, e.g. for sanitizer builds).
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include "cli_run.hpp"

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const std::string kSource = MLOCO_SOURCE_DIR;
const std::string kData = kSource + "/tests/data";
const std::string kBad = kData + "/bad";

struct Case {
  std::string name;
  int exit_code = 0;
  std::string fragment;
  std::string arguments;
  int line = 0;
};

std::string trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t");
  if (begin == std::string::npos) return "";
  const auto end = s.find_last_not_of(" \t\r");
  return s.substr(begin, end - begin + 1);
}

std::vector<Case> readManifest() {
  std::ifstream in(kBad + "/MANIFEST");
  std::vector<Case> cases;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    std::vector<std::string> parts;
    std::size_t from = 0;
    for (int k = 0; k < 3; ++k) {
      const std::size_t bar = line.find(" | ", from);
      if (bar == std::string::npos) break;
      parts.push_back(trim(line.substr(from, bar - from)));
      from = bar + 3;
    }
    parts.push_back(trim(line.substr(from)));
    Case c;
    c.line = number;
    if (parts.size() != 4) {
      c.name = "<malformed line " + std::to_string(number) + ">";
      c.exit_code = -1;
      cases.push_back(c);
      continue;
    }
    c.name = parts[0];
    c.exit_code = std::atoi(parts[1].c_str());
    c.fragment = parts[2];
    c.arguments = parts[3];
    cases.push_back(c);
  }
  return cases;
}

/// URDF generators for reproducers too large to keep as files.
std::string generate(const std::string& kind, int n) {
  std::ostringstream out;
  const char* inertial =
      "<inertial><mass value=\"1\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" "
      "iyz=\"0\"/>"
      "</inertial>";
  if (kind == "deep_xml") {
    out << "<robot name=\"deep\"><link name=\"a\">";
    for (int i = 0; i < n; ++i) out << "<x>";
    for (int i = 0; i < n; ++i) out << "</x>";
    out << "</link></robot>\n";
    return out.str();
  }
  out << "<robot name=\"" << kind << "\">\n";
  for (int i = 0; i < n; ++i) {
    out << "<link name=\"l" << i << "\">" << inertial
        << "<collision><geometry><box size=\"0.05 0.05 0.05\"/></geometry></collision></link>\n";
    if (i > 0)
      out << "<joint name=\"j" << i << "\" type=\"fixed\"><parent link=\"l" << (kind == "star" ? 0 : i - 1)
          << "\"/><child link=\"l" << i << "\"/><origin xyz=\"0 0 -0.01\"/></joint>\n";
  }
  out << "</robot>\n";
  return out.str();
}

/// Replaces the placeholders of the manifest (see its header); creates what they name in `tmp`.
std::string expand(std::string args, const fs::path& tmp) {
  const auto replaceAll = [&](const std::string& key, const std::string& value) {
    for (std::size_t at = args.find(key); at != std::string::npos; at = args.find(key, at + value.size()))
      args.replace(at, key.size(), value);
  };
  replaceAll("{bad}", kBad);
  replaceAll("{data}", kData);
  replaceAll("{root}", kSource);
  if (args.find("{fifo}") != std::string::npos) {
    const std::string fifo = (tmp / "fifo").string();
    ::mkfifo(fifo.c_str(), 0600);
    replaceAll("{fifo}", fifo);
  }
  for (std::size_t at = args.find("{copy:"); at != std::string::npos; at = args.find("{copy:")) {
    const std::size_t end = args.find('}', at);
    const std::string file = args.substr(at + 6, end - at - 6);
    const fs::path copy = tmp / fs::path(file).filename();
    if (!fs::exists(copy)) fs::copy_file(kData + "/" + file, copy);
    args.replace(at, end - at + 1, copy.string());
  }
  for (std::size_t at = args.find("{link:"); at != std::string::npos; at = args.find("{link:")) {
    const std::size_t end = args.find('}', at);
    const std::string spec = args.substr(at + 6, end - at - 6);
    const std::size_t colon = spec.rfind(':');
    const fs::path link = tmp / spec.substr(colon + 1);
    fs::create_symlink(spec.substr(0, colon), link);
    args.replace(at, end - at + 1, link.string());
  }
  for (std::size_t at = args.find("{gen:"); at != std::string::npos; at = args.find("{gen:")) {
    const std::size_t end = args.find('}', at);
    const std::string spec = args.substr(at + 5, end - at - 5);
    const std::size_t colon = spec.find(':');
    const std::string kind = spec.substr(0, colon);
    const int n = std::atoi(spec.substr(colon + 1).c_str());
    const fs::path file = tmp / (kind + "_" + std::to_string(n) + ".urdf");
    std::ofstream(file) << generate(kind, n);
    args.replace(at, end - at + 1, file.string());
  }
  replaceAll("{tmp}", tmp.string());
  return args;
}

using CliResult = mloco::testing::CliRun;

CliResult runMloco(const std::string& args) {
  return mloco::testing::runMloco(args, true, 60);
}

TEST(BadInputCorpus, ManifestListsEveryFileOfTheCorpus) {
  const auto cases = readManifest();
  ASSERT_GE(cases.size(), 40u);
  std::string all;
  for (const auto& c : cases) {
    EXPECT_GE(c.exit_code, 0) << c.name;
    all += c.arguments + "\n";
  }
  for (const auto& entry : fs::directory_iterator(kBad)) {
    const std::string name = entry.path().filename().string();
    if (name == "MANIFEST") continue;
    EXPECT_NE(all.find("{bad}/" + name), std::string::npos) << name << " is used by no case of the MANIFEST";
  }
}

TEST(BadInputCorpus, EveryCaseExitsCleanlyWithItsMessageAndQuickly) {
  const char* bound_env = std::getenv("MLOCO_CORPUS_SECONDS");
  const double bound = bound_env ? std::atof(bound_env) : 5.0;
  const fs::path root = fs::temp_directory_path() / ("mloco_corpus_" + std::to_string(::getpid()));
  for (const Case& c : readManifest()) {
    const fs::path tmp = root / c.name;
    fs::create_directories(tmp);
    const std::string args = expand(c.arguments, tmp);
    const CliResult r = runMloco(args);
    SCOPED_TRACE("MANIFEST line " + std::to_string(c.line) + ": " + c.name + ": mloco " + args);
    EXPECT_EQ(r.code, c.exit_code) << r.output;
    EXPECT_LT(r.code, 128) << "killed by a signal";
    EXPECT_NE(r.output.find(c.fragment), std::string::npos) << "expected \"" << c.fragment << "\" in:\n"
                                                            << r.output;
    EXPECT_LT(r.seconds, bound) << "took " << r.seconds << " s";
    EXPECT_EQ(r.output.find("internal error"), std::string::npos) << r.output;
  }
  // Nothing that was named as an output but refused may have been replaced.
  struct stat st {};
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  ASSERT_EQ(::stat("/dev/full", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  fs::remove_all(root);
}

}  // namespace
