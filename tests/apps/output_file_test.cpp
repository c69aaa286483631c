// core/output_file and core/input_file: outputs never replace anything but a regular file, every write
// is checked, and inputs that are not regular files or are too large are refused without blocking.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/errors.hpp"
#include "core/input_file.hpp"
#include "core/output_file.hpp"

namespace {

namespace fs = std::filesystem;
using mloco::core::ExitCode;
using mloco::core::InputError;

class OutputFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mloco_output_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  static std::string read(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  std::size_t entries() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()));
  }
  fs::path dir_;
};

/// Runs `f` expecting an InputError with BadInput whose message contains `fragment`.
template <typename F>
void expectRefused(F f, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "not refused; expected \"" << fragment << "\"";
  } catch (const InputError& e) {
    EXPECT_EQ(e.code(), ExitCode::BadInput) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST_F(OutputFile, WritesAndReplacesARegularFileLeavingNoTemporary) {
  const std::string p = path("out.txt");
  mloco::core::writeOutputFile(p, "first");
  EXPECT_EQ(read(p), "first");
  ::chmod(p.c_str(), 0640);
  mloco::core::writeOutputFile(p, "second, longer");
  EXPECT_EQ(read(p), "second, longer");
  EXPECT_EQ(fs::status(p).permissions() & fs::perms::all, fs::perms(0640));  // kept
  EXPECT_EQ(entries(), 1u);
}

TEST_F(OutputFile, RefusesDevicesDirectoriesFifosAndProcFiles) {
  struct stat before {};
  ASSERT_EQ(::stat("/dev/null", &before), 0);
  expectRefused([] { mloco::core::writeOutputFile("/dev/null", "x"); }, "character device");
  expectRefused([] { mloco::core::checkOutputFile("/dev/null"); }, "character device");
  expectRefused([] { mloco::core::writeOutputFile("/dev/full", "x"); }, "character device");
  struct stat after {};
  ASSERT_EQ(::stat("/dev/null", &after), 0);
  EXPECT_TRUE(S_ISCHR(after.st_mode));
  EXPECT_EQ(before.st_ino, after.st_ino);
  expectRefused([&] { mloco::core::writeOutputFile(dir_.string(), "x"); }, "directory");
  const std::string fifo = path("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  expectRefused([&] { mloco::core::writeOutputFile(fifo, "x"); }, "FIFO");
  EXPECT_TRUE(fs::is_fifo(fifo));
  expectRefused([] { mloco::core::checkOutputFile("/proc/self/status"); }, "pseudo file system");
  expectRefused([] { mloco::core::writeOutputFile("/proc/self/mem", "x"); }, "pseudo file system");
  expectRefused([] { mloco::core::checkOutputFile("/nonexistent_dir_for_mloco/x.bin"); }, "does not exist");
}

TEST_F(OutputFile, WritesThroughALinkToARegularFileAndRefusesOtherLinks) {
  const std::string target = path("target.txt");
  mloco::core::writeOutputFile(target, "old");
  const std::string link = path("link.txt");
  fs::create_symlink(target, link);
  mloco::core::writeOutputFile(link, "new");
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(read(target), "new");

  const std::string to_device = path("to_null");
  fs::create_symlink("/dev/null", to_device);
  expectRefused([&] { mloco::core::writeOutputFile(to_device, "x"); }, "which is a character device");
  EXPECT_TRUE(fs::is_symlink(to_device));
  const std::string dangling = path("dangling");
  fs::create_symlink(path("nothing_here"), dangling);
  expectRefused([&] { mloco::core::writeOutputFile(dangling, "x"); }, "symbolic link");
  EXPECT_FALSE(fs::exists(path("nothing_here")));
}

TEST_F(OutputFile, APlantedTemporaryNameCannotRedirectTheWrite) {
  // The old writer used PATH.tmp; a link planted there must not lead the write to its target.
  const std::string victim = path("victim.txt");
  mloco::core::writeOutputFile(victim, "precious");
  fs::create_symlink(victim, path("out.bin.tmp"));
  mloco::core::writeOutputFile(path("out.bin"), "data");
  EXPECT_EQ(read(victim), "precious");
  EXPECT_EQ(read(path("out.bin")), "data");
}

TEST_F(OutputFile, AFailedWriteIsAnErrorAndLeavesTheOldFile) {
  const std::string p = path("big.bin");
  mloco::core::writeOutputFile(p, "old");
  // A child process with a 1 kB file-size limit: write() fails with EFBIG, as on a full disk.
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{1024, 1024};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    try {
      mloco::core::writeOutputFile(p, std::string(1 << 20, 'x'));
    } catch (const InputError& e) {
      _exit(std::string(e.what()).find("cannot write") != std::string::npos ? 42 : 1);
    }
    _exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 42);
  EXPECT_EQ(read(p), "old");
  EXPECT_EQ(entries(), 1u);  // the temporary was removed
}

TEST_F(OutputFile, AnOutputThatIsAnInputIsRefused) {
  const std::string input = path("in.bin");
  mloco::core::writeOutputFile(input, "input");
  expectRefused([&] { mloco::core::checkOutputFile(input, {input}, "--html"); }, "also an input");
  fs::create_hard_link(input, path("same.bin"));
  expectRefused([&] { mloco::core::checkOutputFile(path("same.bin"), {input}); }, "also an input");
  const std::string dotted = (dir_ / "." / "in.bin").string();
  expectRefused([&] { mloco::core::checkOutputFile(dotted, {input}); }, "also an input");
  EXPECT_NO_THROW(mloco::core::checkOutputFile(path("other.bin"), {input}));
  EXPECT_EQ(read(input), "input");
}

TEST_F(OutputFile, OutputDirectoryChecks) {
  const std::string file = path("a_file");
  mloco::core::writeOutputFile(file, "x");
  expectRefused([&] { mloco::core::checkOutputDirectory(file, {"r.json"}); }, "not a directory");
  expectRefused([&] { mloco::core::checkOutputDirectory(file + "/sub", {"r.json"}); }, "cannot be created");
  EXPECT_NO_THROW(mloco::core::checkOutputDirectory(path("new/deeper"), {"r.json"}));
  EXPECT_FALSE(fs::exists(path("new")));  // checking creates nothing
  fs::create_directories(path("out"));
  ASSERT_EQ(::mkfifo(path("out/r.json").c_str(), 0600), 0);
  expectRefused([&] { mloco::core::checkOutputDirectory(path("out"), {"r.json"}); }, "FIFO");
  expectRefused([] { mloco::core::checkOutputDirectory("/proc/self", {"r.json"}); }, "pseudo file system");
  mloco::core::createOutputDirectory(path("made/here"));
  EXPECT_TRUE(fs::is_directory(path("made/here")));
  expectRefused([&] { mloco::core::createOutputDirectory(file + "/sub"); }, "cannot create");
}

TEST_F(OutputFile, InputsMustBeRegularFilesWithinTheLimit) {
  const auto start = std::chrono::steady_clock::now();
  const std::string fifo = path("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string& p : {fifo, std::string("/dev/zero"), dir_.string()}) {
    try {
      mloco::core::readInputFile(p, 1000, "world", "--limit-text-mb");
      ADD_FAILURE() << p << " was read";
    } catch (const InputError& e) {
      EXPECT_EQ(e.code(), ExitCode::MissingFile) << e.what();
      EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
    }
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 2.0);
  const std::string big = path("big.yaml");
  mloco::core::writeOutputFile(big, std::string(2000, 'x'));
  EXPECT_EQ(mloco::core::readInputFile(big, 2000, "world", "--limit-text-mb").size(), 2000u);
  try {
    mloco::core::readInputFile(big, 1999, "world", "--limit-text-mb");
    ADD_FAILURE() << "over the limit was read";
  } catch (const InputError& e) {
    EXPECT_EQ(e.code(), ExitCode::BadInput);
    EXPECT_NE(std::string(e.what()).find("--limit-text-mb"), std::string::npos) << e.what();
  }
  try {
    mloco::core::readInputFile(path("missing"), 10, "world", "--limit-text-mb");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.code(), ExitCode::MissingFile);
  }
}

}  // namespace
