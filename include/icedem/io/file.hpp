// SPDX-License-Identifier: MIT
// Whole-file outputs (summaries, tables, parameter files): written to a temporary beside the target and renamed
// over it, every write checked, so that a full disk or an unwritable folder is an error and never a half file.
#pragma once

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <system_error>

namespace icedem::io {

namespace detail {

/// " (<strerror(errno)>)" when errno says why a stream failed, else "": the reason (No space left on device,
/// Permission denied, Not a directory) is what a user needs to fix it.
inline std::string errno_reason() {
  const int e = errno;
  return e != 0 ? std::string(" (") + std::strerror(e) + ")" : std::string();
}

}  // namespace detail

/// Writes `path` whole or not at all: `body` writes into `path.tmp` (same folder, so the rename is atomic on POSIX),
/// which is flushed and closed with the stream's state checked after each, then renamed over `path`. Creates missing
/// parent folders. On any failure (the folder cannot be made or is not writable, the disk is full, the rename fails)
/// the temporary is removed, an earlier `path` is left as it was, and std::runtime_error names the file and the
/// reason; an exception thrown by `body` also removes the temporary and propagates.
inline void write_file_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& body) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (path.has_parent_path()) {
    fs::create_directories(path.parent_path(), ec);
    if (ec) {
      throw std::runtime_error("cannot write " + path.string() + ": cannot create its folder " +
                               path.parent_path().string() + " (" + ec.message() + ")");
    }
  }
  fs::path tmp = path;
  tmp += ".tmp";
  const auto fail = [&](const std::string& what) {
    fs::remove(tmp, ec);
    throw std::runtime_error(what);
  };
  {
    errno = 0;
    std::ofstream out(tmp, std::ios::out | std::ios::trunc | std::ios::binary);
    if (!out) fail("cannot open " + tmp.string() + " for writing" + detail::errno_reason());
    errno = 0;
    try {
      body(out);
    } catch (...) {
      out.close();
      fs::remove(tmp, ec);
      throw;
    }
    // A write of the body that filled the buffer reached the disk already: errno says why it failed.
    if (!out) fail("writing " + path.string() + " failed" + detail::errno_reason() + "; it was left as it was");
    errno = 0;
    out.flush();
    if (!out) fail("writing " + path.string() + " failed" + detail::errno_reason() + "; it was left as it was");
    out.close();
    if (!out) fail("writing " + path.string() + " failed" + detail::errno_reason() + "; it was left as it was");
  }
  fs::rename(tmp, path, ec);
  if (ec) fail("cannot move " + tmp.string() + " over " + path.string() + " (" + ec.message() + ")");
}

/// Makes the output folder `dir` (and its parents) and proves it writable by writing and removing a small file in
/// it, so that a run refuses an unwritable output_dir before any work instead of after it. Throws std::runtime_error
/// naming the folder and the reason (Not a directory, Permission denied, Read-only file system, No space left on
/// device).
inline void require_writable_folder(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir, ec)) {
    throw std::runtime_error("output_dir = " + dir.string() + ": cannot create the folder (" +
                             (ec ? ec.message() : std::string("a file of that name is in the way")) + ")");
  }
  const fs::path probe = dir / ".icedem-write-check";
  try {
    write_file_atomically(probe, [](std::ostream& os) { os << "icedem\n"; });
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("output_dir = " + dir.string() + " is not writable: " + e.what());
  }
  fs::remove(probe, ec);
}

/// Writes `text` to `path` whole or not at all (write_file_atomically).
inline void write_text_file(const std::filesystem::path& path, const std::string& text) {
  write_file_atomically(path, [&](std::ostream& os) { os << text; });
}

}  // namespace icedem::io
