// SPDX-License-Identifier: MIT
// Binary archive of named arrays: the format of simulation checkpoints (host-only).
#pragma once

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace icedem::io {

/// Layout: the 16-byte magic "icedem-archive\0\0", a format version (u32), then records of
/// [name length u32][name][element size u32][count u64][count * element size bytes], in the
/// order written. Elements are raw bytes of trivially copyable types (little-endian host and
/// CUDA device share one layout), so an archive written on one backend reads on any other of
/// the same build. The reader checks every name, element size and count against what it
/// expects and names the first mismatch.
inline constexpr char archive_magic[16] = {'i', 'c', 'e', 'd', 'e', 'm', '-', 'a', 'r', 'c', 'h', 'i', 'v', 'e', 0, 0};
/// Raised whenever the records a checkpoint holds change, so that an older file is refused by
/// its version rather than by a record name. 2: contact history and energy per bond (the pair of
/// a bond is the bond's), one stored torque per pair and bond. 3: element flags (released and
/// retired elements change them during a run).
inline constexpr std::uint32_t archive_version = 3;

/// Writes an archive to `path` through `path.tmp`, renamed over `path` by commit(): a run
/// killed while writing leaves the previous archive whole.
class ArchiveWriter {
 public:
  explicit ArchiveWriter(std::filesystem::path path) : path_(std::move(path)), tmp_(path_.string() + ".tmp") {
    if (path_.has_parent_path()) std::filesystem::create_directories(path_.parent_path());
    out_.open(tmp_, std::ios::binary | std::ios::trunc);
    if (!out_) throw std::runtime_error("cannot open " + tmp_.string() + " for writing");
    raw(archive_magic, sizeof archive_magic);
    raw(&archive_version, sizeof archive_version);
  }

  template <class U>
  void array(const std::string& name, std::span<const U> values) {
    static_assert(std::is_trivially_copyable_v<U>);
    const auto len = static_cast<std::uint32_t>(name.size());
    const auto size = static_cast<std::uint32_t>(sizeof(U));
    const auto count = static_cast<std::uint64_t>(values.size());
    raw(&len, sizeof len);
    raw(name.data(), name.size());
    raw(&size, sizeof size);
    raw(&count, sizeof count);
    raw(values.data(), values.size_bytes());
  }
  template <class U>
  void array(const std::string& name, const std::vector<U>& values) {
    array(name, std::span<const U>(values));
  }
  template <class U>
  void value(const std::string& name, const U& v) {
    array(name, std::span<const U>(&v, 1));
  }

  /// Closes the file and moves it into place.
  void commit() {
    out_.close();
    if (!out_) throw std::runtime_error("writing " + tmp_.string() + " failed (disk full?)");
    std::filesystem::rename(tmp_, path_);
  }

 private:
  void raw(const void* p, std::size_t n) {
    out_.write(static_cast<const char*>(p), static_cast<std::streamsize>(n));
    if (!out_) throw std::runtime_error("writing " + tmp_.string() + " failed (disk full?)");
  }
  std::filesystem::path path_, tmp_;
  std::ofstream out_;
};

/// Reads an archive record by record, in the order it was written.
class ArchiveReader {
 public:
  explicit ArchiveReader(std::filesystem::path path) : path_(std::move(path)) {
    in_.open(path_, std::ios::binary);
    if (!in_) throw std::runtime_error("cannot open checkpoint " + path_.string());
    bytes_ = std::filesystem::file_size(path_);
    char magic[sizeof archive_magic];
    std::uint32_t version = 0;
    if (!read_raw(magic, sizeof magic) || std::memcmp(magic, archive_magic, sizeof magic) != 0)
      throw std::runtime_error(path_.string() + " is not an icedem archive (bad magic)");
    if (!read_raw(&version, sizeof version) || version != archive_version)
      throw std::runtime_error(path_.string() + ": archive version " + std::to_string(version) + ", this build reads " +
                               std::to_string(archive_version));
  }

  /// The next record, which must be called `name` with elements of U; `expected` (when not
  /// -1) is the element count it must have.
  template <class U>
  std::vector<U> array(const std::string& name, std::int64_t expected = -1) {
    static_assert(std::is_trivially_copyable_v<U>);
    std::uint32_t len = 0, size = 0;
    std::uint64_t count = 0;
    if (!read_raw(&len, sizeof len) || len > 256) fail("a record name (expected " + name + ")");
    std::string got(len, '\0');
    if (!read_raw(got.data(), len)) fail("record " + name);
    if (got != name)
      throw std::runtime_error(path_.string() + ": record \"" + got + "\" where \"" + name + "\" was expected");
    if (!read_raw(&size, sizeof size) || !read_raw(&count, sizeof count)) fail("the size of " + name);
    if (size != sizeof(U))
      throw std::runtime_error(path_.string() + ": record \"" + name + "\" has " + std::to_string(size) +
                               "-byte elements, this build uses " + std::to_string(sizeof(U)) +
                               " (another scalar type or a changed layout)");
    if (expected >= 0 && count != static_cast<std::uint64_t>(expected))
      throw std::runtime_error(path_.string() + ": record \"" + name + "\" has " + std::to_string(count) +
                               " elements, the simulation has " + std::to_string(expected));
    const auto left = bytes_ - static_cast<std::uint64_t>(in_.tellg());
    if (count > left / sizeof(U)) fail("the data of " + name);
    std::vector<U> out(count);
    if (!read_raw(out.data(), count * sizeof(U))) fail("the data of " + name);
    return out;
  }
  template <class U>
  U value(const std::string& name) {
    return array<U>(name, 1)[0];
  }

 private:
  bool read_raw(void* p, std::size_t n) {
    in_.read(static_cast<char*>(p), static_cast<std::streamsize>(n));
    return static_cast<std::size_t>(in_.gcount()) == n;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(path_.string() + " is truncated: it ends before " + what);
  }
  std::filesystem::path path_;
  std::ifstream in_;
  std::uint64_t bytes_ = 0;
};

}  // namespace icedem::io
