#pragma once
// A minimal binary state format for checkpoints: plain values appended to a byte buffer
// and read back in the same order. Checkpoints are read by the same build that wrote them
// (plus a format version in the checkpoint header), so no schema or endianness handling.
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace gammarl {

class StateWriter {
 public:
  template <typename T>
  void write(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    // resize + memcpy rather than insert: g++ 12 warns falsely (-Wstringop-overflow) about
    // inserting into an empty vector.
    const size_t at = data_.size();
    data_.resize(at + sizeof(T));
    std::memcpy(data_.data() + at, &value, sizeof(T));
  }
  template <typename T>
  void write_vector(const std::vector<T>& values) {
    write<uint64_t>(values.size());
    const auto* bytes = reinterpret_cast<const uint8_t*>(values.data());
    data_.insert(data_.end(), bytes, bytes + values.size() * sizeof(T));
  }
  void write_string(const std::string& text) {
    write_vector(std::vector<char>(text.begin(), text.end()));
  }
  const std::vector<uint8_t>& data() const { return data_; }

 private:
  std::vector<uint8_t> data_;
};

class StateReader {
 public:
  explicit StateReader(const std::vector<uint8_t>& data) : data_(data) {}
  template <typename T>
  T read() {
    static_assert(std::is_trivially_copyable_v<T>);
    std::array<std::byte, sizeof(T)> bytes;  // T need not be default-constructible
    take(bytes.data(), sizeof(T));
    return std::bit_cast<T>(bytes);
  }
  template <typename T>
  std::vector<T> read_vector() {
    const auto size = read<uint64_t>();
    if (size > (data_.size() - offset_) / sizeof(T))
      throw std::runtime_error("checkpoint state is truncated");
    std::vector<T> values(size);
    take(values.data(), size * sizeof(T));
    return values;
  }
  std::string read_string() {
    const auto chars = read_vector<char>();
    return {chars.begin(), chars.end()};
  }
  bool done() const { return offset_ == data_.size(); }

 private:
  void take(void* out, size_t size) {
    if (size > data_.size() - offset_) throw std::runtime_error("checkpoint state is truncated");
    if (size == 0) return;  // an empty vector's data() may be null: memcpy must not see it
    std::memcpy(out, data_.data() + offset_, size);
    offset_ += size;
  }
  const std::vector<uint8_t>& data_;
  size_t offset_ = 0;
};

}  // namespace gammarl
