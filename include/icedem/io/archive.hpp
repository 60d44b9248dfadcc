// SPDX-License-Identifier: MIT
// Binary archive of named arrays: the format of simulation checkpoints (host-only).
#pragma once

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <span>
#include <stdexcept>
#include <string>
#include <system_error>
#include <type_traits>
#include <vector>

namespace icedem::io {

/// Layout: the 16-byte magic "icedem-archive\0\0", a format version (u32), then records of
/// [name length u32][name][element size u32][count u64][count * element size bytes], in the
/// order written, and a 16-byte trailer: the tag "fnv1a64\0" and the FNV-1a 64 checksum (u64)
/// of every byte before the trailer. Elements are raw bytes of trivially copyable types
/// (little-endian host and CUDA device share one layout), so an archive written on one backend
/// reads on any other of the same build. The reader refuses a file whose magic, version or
/// checksum is wrong before it hands out any record, then checks every name, element size and
/// count against what it expects and names the first mismatch.
inline constexpr char archive_magic[16] = {'i', 'c', 'e', 'd', 'e', 'm', '-', 'a', 'r', 'c', 'h', 'i', 'v', 'e', 0, 0};
/// Raised whenever the records a checkpoint holds change, so that an older file is refused by
/// its version rather than by a record name. 2: contact history and energy per bond (the pair of
/// a bond is the bond's), one stored torque per pair and bond. 3: element flags (released and
/// retired elements change them during a run). 4: the checksum trailer, and the record "run" of
/// checkpoints (what the program that wrote it simulated, beside the model).
inline constexpr std::uint32_t archive_version = 4;
/// The first 8 bytes of the trailer.
inline constexpr char archive_trailer_tag[8] = {'f', 'n', 'v', '1', 'a', '6', '4', 0};
/// Bytes of the trailer: its tag and the checksum.
inline constexpr std::size_t archive_trailer_bytes = sizeof archive_trailer_tag + sizeof(std::uint64_t);
/// FNV-1a 64's offset basis: the checksum of no bytes.
inline constexpr std::uint64_t fnv1a64_basis = 1469598103934665603ull;

/// FNV-1a 64 (Fowler, Noll, Vo) of `n` bytes at `p`, continued from `h` (the checksum of the bytes
/// before them; fnv1a64_basis to start).
inline std::uint64_t fnv1a64(const void* p, std::size_t n, std::uint64_t h = fnv1a64_basis) {
  const auto* b = static_cast<const unsigned char*>(p);
  for (std::size_t k = 0; k < n; ++k) h = (h ^ b[k]) * 1099511628211ull;
  return h;
}

namespace detail {
/// " (<strerror(errno)>)" when errno says why a write failed (No space left on device), else "".
inline std::string archive_errno_reason() {
  const int e = errno;
  return e != 0 ? std::string(" (") + std::strerror(e) + ")" : std::string();
}
inline std::string archive_hex(std::uint64_t v) {
  char b[24];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}
}  // namespace detail

/// Writes an archive to `path` through `path.tmp`, renamed over `path` by commit(): a run
/// killed while writing leaves the previous archive whole. A write that fails (a full disk)
/// throws std::runtime_error naming the file and the reason, and removes the temporary.
class ArchiveWriter {
 public:
  explicit ArchiveWriter(std::filesystem::path path) : path_(std::move(path)), tmp_(path_.string() + ".tmp") {
    if (path_.has_parent_path()) std::filesystem::create_directories(path_.parent_path());
    errno = 0;
    out_.open(tmp_, std::ios::binary | std::ios::trunc);
    if (!out_)
      throw std::runtime_error("cannot open " + tmp_.string() + " for writing" + detail::archive_errno_reason());
    raw(archive_magic, sizeof archive_magic);
    raw(&archive_version, sizeof archive_version);
  }
  ArchiveWriter(const ArchiveWriter&) = delete;
  ArchiveWriter& operator=(const ArchiveWriter&) = delete;
  /// An archive never committed (a failed write, an exception while writing) leaves no temporary.
  ~ArchiveWriter() {
    if (committed_) return;
    out_.close();
    std::error_code ignored;
    std::filesystem::remove(tmp_, ignored);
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

  /// Appends the checksum trailer, closes the file and moves it into place.
  void commit() {
    const std::uint64_t sum = sum_;
    raw(archive_trailer_tag, sizeof archive_trailer_tag);
    raw(&sum, sizeof sum);
    errno = 0;
    out_.close();
    if (!out_) fail();
    std::filesystem::rename(tmp_, path_);
    committed_ = true;
  }

 private:
  void raw(const void* p, std::size_t n) {
    errno = 0;
    out_.write(static_cast<const char*>(p), static_cast<std::streamsize>(n));
    if (!out_) fail();
    sum_ = fnv1a64(p, n, sum_);
  }
  [[noreturn]] void fail() const {
    throw std::runtime_error("writing " + path_.string() + " failed" + detail::archive_errno_reason() +
                             "; an earlier one is left as it was");
  }
  std::filesystem::path path_, tmp_;
  std::ofstream out_;
  std::uint64_t sum_ = fnv1a64_basis;
  bool committed_ = false;
};

/// Reads an archive record by record, in the order it was written. Opening it checks the magic,
/// the version and the checksum over the whole file (one pass before the first record).
class ArchiveReader {
 public:
  explicit ArchiveReader(std::filesystem::path path) : path_(std::move(path)) {
    if (!std::filesystem::is_regular_file(path_))
      throw std::runtime_error("cannot open checkpoint " + path_.string() +
                               (std::filesystem::exists(path_) ? " (not a regular file)" : " (no such file)"));
    in_.open(path_, std::ios::binary);
    if (!in_) throw std::runtime_error("cannot open checkpoint " + path_.string());
    const std::uint64_t size = std::filesystem::file_size(path_);
    char magic[sizeof archive_magic];
    std::uint32_t version = 0;
    if (!read_raw(magic, sizeof magic) || std::memcmp(magic, archive_magic, sizeof magic) != 0)
      throw std::runtime_error(path_.string() + " is not an icedem archive (bad magic)");
    if (!read_raw(&version, sizeof version))
      throw std::runtime_error(path_.string() + " is truncated: it ends inside its header");
    if (version != archive_version)
      throw std::runtime_error(path_.string() + ": archive version " + std::to_string(version) + ", this build reads " +
                               std::to_string(archive_version) +
                               " (written by another version of icedem, or damaged; start the run afresh)");
    const std::uint64_t header = sizeof archive_magic + sizeof version;
    char tag[sizeof archive_trailer_tag];
    std::uint64_t stored = 0;
    if (size < header + archive_trailer_bytes || !in_.seekg(std::streamoff(size - archive_trailer_bytes)) ||
        !read_raw(tag, sizeof tag) || std::memcmp(tag, archive_trailer_tag, sizeof tag) != 0 ||
        !read_raw(&stored, sizeof stored))
      throw std::runtime_error(path_.string() + " is truncated: it does not end with the checksum trailer (" +
                               std::to_string(size) + " bytes; a copy cut short, or not an archive written whole)");
    bytes_ = size - archive_trailer_bytes;
    // The checksum of every byte before the trailer, read in 1 MiB pieces.
    in_.seekg(0);
    std::vector<char> buf(std::size_t(1) << 20);
    std::uint64_t sum = fnv1a64_basis, left = bytes_;
    while (left > 0) {
      const auto n = static_cast<std::size_t>(std::min<std::uint64_t>(left, buf.size()));
      if (!read_raw(buf.data(), n)) throw std::runtime_error("reading " + path_.string() + " failed");
      sum = fnv1a64(buf.data(), n, sum);
      left -= n;
    }
    if (sum != stored)
      throw std::runtime_error(path_.string() + " is damaged: its checksum (FNV-1a 64 of its first " +
                               std::to_string(bytes_) + " bytes) is " + detail::archive_hex(sum) +
                               ", the file records " + detail::archive_hex(stored) +
                               " (bytes changed after it was written: a disk or copy error, or an edit)");
    in_.seekg(std::streamoff(header));
  }

  /// The next record, which must be called `name` with elements of U; `expected` (when not
  /// -1) is the element count it must have.
  template <class U>
  std::vector<U> array(const std::string& name, std::int64_t expected = -1) {
    static_assert(std::is_trivially_copyable_v<U>);
    std::uint32_t len = 0, size = 0;
    std::uint64_t count = 0;
    if (!take(&len, sizeof len) || len > 256) fail("a record name (expected " + name + ")");
    std::string got(len, '\0');
    if (!take(got.data(), len)) fail("record " + name);
    if (got != name)
      throw std::runtime_error(path_.string() + ": record \"" + got + "\" where \"" + name + "\" was expected");
    if (!take(&size, sizeof size) || !take(&count, sizeof count)) fail("the size of " + name);
    if (size != sizeof(U))
      throw std::runtime_error(path_.string() + ": record \"" + name + "\" has " + std::to_string(size) +
                               "-byte elements, this build uses " + std::to_string(sizeof(U)) +
                               " (another scalar type or a changed layout)");
    if (expected >= 0 && count != static_cast<std::uint64_t>(expected))
      throw std::runtime_error(path_.string() + ": record \"" + name + "\" has " + std::to_string(count) +
                               " elements, the simulation has " + std::to_string(expected));
    if (count > (bytes_ - position()) / sizeof(U)) fail("the data of " + name);
    std::vector<U> out(count);
    if (!take(out.data(), count * sizeof(U))) fail("the data of " + name);
    return out;
  }
  template <class U>
  U value(const std::string& name) {
    return array<U>(name, 1)[0];
  }

  /// Checks that the records read so far are all the file holds (the reader of a build whose
  /// records are those of the writer reads it to its end).
  void finish() {
    if (position() != bytes_)
      throw std::runtime_error(path_.string() + ": " + std::to_string(bytes_ - position()) +
                               " bytes of records after the last one this build reads");
  }

 private:
  bool read_raw(void* p, std::size_t n) {
    in_.read(static_cast<char*>(p), static_cast<std::streamsize>(n));
    return static_cast<std::size_t>(in_.gcount()) == n;
  }
  /// Reads n bytes of records: false where they would pass the records' end (the trailer is no
  /// record).
  bool take(void* p, std::size_t n) { return n <= bytes_ - position() && read_raw(p, n); }
  /// Where the next record starts.
  std::uint64_t position() { return static_cast<std::uint64_t>(in_.tellg()); }
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(path_.string() + " is truncated: it ends before " + what);
  }
  std::filesystem::path path_;
  std::ifstream in_;
  std::uint64_t bytes_ = 0;  ///< bytes before the trailer
};

}  // namespace icedem::io
