// Outputs are never half-written: a file is written under a temporary name beside its destination and renamed
// over it only once complete, so a crash, a full disk or a bad input leaves either the old file or none.
//
// Only a regular file is ever replaced. Renaming over a device node or a FIFO would swap it for a regular file
// (run as root, `--out /dev/null` would replace the system's /dev/null), and over a folder it fails late, so the
// destination is looked at before the temporary is written and again just before the rename: anything that
// exists and is not a regular file is refused with "<path>: not a regular file, not replaced". A symbolic link
// is followed as the shell's `>` follows it: the file it points at is replaced (its temporary is written beside
// that file, so the rename stays on one file system) and the link stays a link; a link to something that is not
// a regular file is refused like the thing itself, and a link to nothing creates the file it names.
//
// An output of several files (a coat file with its pictures, a stereo set, a fidelity folder) is an
// AtomicFileSet: every file is written under its temporary name first and all are renamed only once every one
// is complete, so a failure part-way leaves none of them.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "core/base/result.h"

namespace urushi {

// Where writing `path` lands: `path` itself, or the file a symbolic link at `path` leads to. "<path>: not a
// regular file, not replaced" when that is a folder, a device, a FIFO or a socket; "<path>: cannot look at the
// destination: <reason>" when it cannot be looked at (a loop of links, a component that is a file).
Result<std::filesystem::path> output_destination(const std::filesystem::path& path);

// A temporary path in the destination's folder; commit() renames it onto the destination, and the destructor
// removes it if commit() was never reached. For libraries (OpenEXR) that insist on writing a path themselves.
// The destination is checked by check() (output_destination above), which commit() repeats; messages name the
// path as given, not the end of its links.
class AtomicPath {
 public:
  explicit AtomicPath(std::filesystem::path destination);
  ~AtomicPath();
  AtomicPath(const AtomicPath&) = delete;
  AtomicPath& operator=(const AtomicPath&) = delete;

  const std::filesystem::path& temporary() const { return temporary_; }
  const std::filesystem::path& destination() const { return destination_; }
  Status check() const;
  Status commit();

 private:
  std::filesystem::path destination_;  // as given
  std::filesystem::path target_;       // where the rename lands: destination_ or the end of its links
  std::filesystem::path temporary_;
  bool committed_ = false;
  friend class AtomicFileSet;  // which removes target_ when a later rename of the set fails
};

// Writes bytes to `path` atomically (check, temporary file, flush, rename). Failures name `path`: "not a regular
// file, not replaced", "cannot create file: <reason>", "cannot write file: <reason>" (a full disk, a file size
// limit), "cannot replace file: <reason>".
Status write_file_atomically(const std::filesystem::path& path, std::span<const std::byte> bytes);

// Several outputs that appear together or not at all. stage() checks a destination and gives the temporary path
// to write it at (with any writer: write_png, write_file_atomically, ...); commit() renames every staged file
// onto its destination, in the order staged. Until then nothing is visible; the destructor removes what was
// staged and not committed. A rename never fails for lack of space (the bytes are on disk by then); one that
// fails otherwise, or finds a node made meanwhile, removes the destinations already renamed, so the set still
// never appears in part.
class AtomicFileSet {
 public:
  AtomicFileSet() = default;
  ~AtomicFileSet();
  AtomicFileSet(const AtomicFileSet&) = delete;
  AtomicFileSet& operator=(const AtomicFileSet&) = delete;

  Result<std::filesystem::path> stage(const std::filesystem::path& destination);
  // stage(), then `write` on the temporary path; a failure it reports naming the temporary names `destination`.
  Status write(const std::filesystem::path& destination,
               const std::function<Status(const std::filesystem::path& temporary)>& write);
  Status commit();

 private:
  std::vector<std::unique_ptr<AtomicPath>> files_;
};

}  // namespace urushi
