#pragma once
// Files that a full disk, a crash or a flipped bit cannot silently damage:
// - write_file_atomically: the bytes go to "<path>.tmp", are flushed and fsynced, then
//   renamed over <path>; a reader sees the old file or the new one, never a part.
// - every failure is an IoError naming the path and the system's reason, e.g.
//   "cannot write 'runs/x/episodes.csv': No space left on device".
// - checksum: xxHash's XXH3 (64 bits), for checkpoint manifests (train/checkpoint).
#include <cstdint>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace gammarl {

class IoError : public std::runtime_error {
 public:
  explicit IoError(const std::string& message) : std::runtime_error(message) {}
};

// "cannot <action> '<path>': <strerror(err)>" as an IoError.
IoError io_error(std::string_view action, const std::filesystem::path& path, int err);

// Writes all of `bytes` to `fd` (retrying short writes and EINTR); false with errno set on
// failure (a full disk: ENOSPC).
bool write_all(int fd, const void* bytes, size_t size);

void write_file_atomically(const std::filesystem::path& path, std::span<const uint8_t> bytes);
void write_file_atomically(const std::filesystem::path& path, std::string_view text);
std::vector<uint8_t> read_file(const std::filesystem::path& path);
// fsync of a folder, so a rename in it survives a power cut.
void sync_directory(const std::filesystem::path& dir);

uint64_t checksum(std::span<const uint8_t> bytes);

// The same checksum over bytes that arrive in pieces (a CSV file row by row).
class StreamingChecksum {
 public:
  StreamingChecksum();
  ~StreamingChecksum();
  StreamingChecksum(const StreamingChecksum&) = delete;
  StreamingChecksum& operator=(const StreamingChecksum&) = delete;
  void reset();
  void update(std::string_view bytes);
  // The bytes of a trivially copyable value (a number, an RNG state), as they are in memory.
  template <typename T>
  void update_value(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    update(std::string_view(reinterpret_cast<const char*>(&value), sizeof(T)));
  }
  uint64_t digest() const;

 private:
  void* state_;  // XXH3_state_t, kept out of this header
};

}  // namespace gammarl
