// Input files (config/input_file.hpp): only regular files are read. A FIFO named as a `base`
// file or an arm used to block the loader for ever, and /dev/zero read as an empty file; both are
// refused now, naming the path, before anything is opened.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <string>
#include <thread>

#include "armtune/config/config.hpp"
#include "armtune/config/input_file.hpp"

using namespace armtune;

namespace {

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("armtune_input_file_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

void write(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }

// The message of the ConfigError loading `path` throws ("" if none).
std::string refusal(const std::string& path) {
  try {
    ConfigDoc::load(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(InputFile, RegularFilesAreRead) {
  const auto p = scratch("plain.toml");
  write(p, "x = 1\n");
  EXPECT_EQ(read_input_file(p.string()), "x = 1\n");
  EXPECT_EQ(ConfigDoc::load(p.string())->root().integer("x", 0, 9), 1);
}

TEST(InputFile, MissingFilesAndDirectoriesAreNamed) {
  const auto dir = scratch("dir.toml");
  std::filesystem::create_directories(dir);
  EXPECT_EQ(refusal(dir.string()), dir.string() + ": is a directory, not an input file");
  const auto missing = scratch("missing.toml");
  EXPECT_EQ(refusal(missing.string()), missing.string() + ": no such file");
}

TEST(InputFile, DevicesAreRefusedNotReadAsEmpty) {
  const auto p = scratch("zero-base.toml");
  write(p, "base = \"/dev/zero\"\n");
  EXPECT_NE(refusal(p.string()).find("base = \"/dev/zero\": is not a regular file"), std::string::npos)
      << refusal(p.string());
}

TEST(InputFile, AFifoIsRefusedWithoutBlocking) {
  const auto fifo = scratch("pipe.toml");
  std::filesystem::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto p = scratch("fifo-base.toml");
  write(p, "base = \"pipe.toml\"\n");
  // Were the loader to open the FIFO, it would block until a writer comes: this one comes after
  // 5 s, so a regression fails the test (an empty document, no error) instead of hanging it.
  std::mutex m;
  std::condition_variable cv;
  bool returned = false;
  std::thread unblock([&] {
    std::unique_lock<std::mutex> lock(m);
    if (cv.wait_for(lock, std::chrono::seconds(5), [&] { return returned; })) return;
    const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
    if (fd >= 0) ::close(fd);
  });
  const std::string message = refusal(p.string());
  {
    std::lock_guard<std::mutex> lock(m);
    returned = true;
  }
  cv.notify_one();
  EXPECT_NE(message.find("pipe.toml\": is not a regular file"), std::string::npos) << message;
  unblock.join();
}

TEST(InputFile, AReaderReplacesTheFileSystem) {
  set_input_file_reader([](const std::string& path, const std::string& named) -> std::string {
    if (path == "/mem/top.toml") return "base = \"under.toml\"\nx = 2\n";
    if (path == "/mem/under.toml") return "x = 1\ny = 3\n";
    throw ConfigError(named + ": no such file");
  });
  auto doc = ConfigDoc::load("/mem/top.toml");
  EXPECT_EQ(doc->root().integer("x", 0, 9), 2);
  EXPECT_EQ(doc->root().integer("y", 0, 9), 3);
  set_input_file_reader(nullptr);
  EXPECT_NE(refusal("/mem/top.toml").find("no such file"), std::string::npos);
}
