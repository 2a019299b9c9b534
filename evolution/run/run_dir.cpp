#include "evolution/run/run_dir.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace rv::evo {

namespace fs = std::filesystem;

RunDir::RunDir(std::string root) : root_(fs::absolute(root).lexically_normal().string()) {}

RunDir::~RunDir() {
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

std::string RunDir::db_path() const { return (fs::path(root_) / "run.db").string(); }
std::string RunDir::config_path() const { return (fs::path(root_) / "config.toml").string(); }
std::string RunDir::best_path() const { return (fs::path(root_) / "best.rv").string(); }
std::string RunDir::individual_dir(int64_t id) const {
  return (fs::path(root_) / "individuals" / std::to_string(id)).string();
}
std::string RunDir::program_path(int64_t id) const {
  return (fs::path(individual_dir(id)) / "program.rv").string();
}
std::string RunDir::training_dir(int64_t id, int attempt) const {
  return (fs::path(individual_dir(id)) / fmt::format("train-{}", attempt)).string();
}

std::string RunDir::evaluation_dir(int64_t id, const std::string& purpose, int replica, int attempt) const {
  return (fs::path(individual_dir(id)) / fmt::format("{}-{}-{}", purpose, replica, attempt)).string();
}

void RunDir::lock() {
  std::string path = (fs::path(root_) / "lock").string();
  lock_fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) throw std::runtime_error(fmt::format("cannot open {}: {}", path, strerror(errno)));
  if (flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    char buf[64] = {};
    ssize_t n = pread(lock_fd_, buf, sizeof buf - 1, 0);
    throw std::runtime_error(fmt::format("the run {} is being evolved by another process{}", root_,
                                         n > 0 ? fmt::format(" (pid {})", std::string(buf, static_cast<std::size_t>(n))) : ""));
  }
  std::string pid = std::to_string(getpid());
  if (ftruncate(lock_fd_, 0) == 0) {
    ssize_t w = pwrite(lock_fd_, pid.data(), pid.size(), 0);
    (void)w;
  }
}

void write_file_atomic(const std::string& path, const std::string& text) {
  fs::path p(path);
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  if (ec) throw std::runtime_error(fmt::format("cannot create {}: {}", p.parent_path().string(), ec.message()));
  std::string tmp = path + ".tmp";
  int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(fmt::format("cannot write {}: {}", tmp, strerror(errno)));
  std::size_t done = 0;
  while (done < text.size()) {
    ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0) {
      int e = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      throw std::runtime_error(fmt::format("cannot write {}: {}", path, strerror(e)));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    int e = errno;
    ::unlink(tmp.c_str());
    throw std::runtime_error(fmt::format("cannot write {}: {}", path, strerror(e)));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    int e = errno;
    ::unlink(tmp.c_str());
    throw std::runtime_error(fmt::format("cannot write {}: {}", path, strerror(e)));
  }
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("cannot read {}", path));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace rv::evo
