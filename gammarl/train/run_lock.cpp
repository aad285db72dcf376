#include "gammarl/train/run_lock.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <fstream>
#include <string>

#include "gammarl/core/error.hpp"
#include "gammarl/core/files.hpp"

namespace gammarl::train {
namespace {

std::string command_line() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (char& c : text)
    if (c == '\0') c = ' ';
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

std::string holder_line() {
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  const auto now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&now));
  return fmt::format("pid {} on {} since {}: {}\n", getpid(), host, stamp, command_line());
}

}  // namespace

RunLock::RunLock(const std::filesystem::path& run_dir) {
  const std::filesystem::path path = run_dir / ".lock";
  fd_ = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    const int err = errno;
    if (err == EROFS || err == EACCES || err == EPERM)
      throw IoError(fmt::format("cannot train in '{}': the folder is not writable ({}); a run "
                                "writes its CSVs and checkpoints there: copy it somewhere "
                                "writable and resume the copy",
                                run_dir.string(), std::strerror(err)));
    throw io_error("open", path, err);
  }
  if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    std::string holder;
    std::ifstream in(path);
    std::getline(in, holder);
    close(fd_);
    fd_ = -1;
    throw UsageError(fmt::format(
        "'{}' is in use by another training ({}): wait for it to end, or stop it (SIGTERM "
        "checkpoints it), then resume",
        run_dir.string(), holder.empty() ? "its holder is not recorded" : holder));
  }
  const std::string line = holder_line();
  if (ftruncate(fd_, 0) != 0 || !write_all(fd_, line.data(), line.size())) {
    const int err = errno;
    close(fd_);
    fd_ = -1;
    throw io_error("write", path, err);
  }
}

RunLock::~RunLock() {
  if (fd_ >= 0) close(fd_);  // releases the flock
}

}  // namespace gammarl::train
