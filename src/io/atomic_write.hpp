// Atomic file replacement: a kill (or a throw) at any moment never leaves a half-written target.
// Every file is written to "<path>.tmp" in the same directory (rename() is only atomic within
// one file system), flushed, fsync'ed, closed, then rename()d over "<path>".
//
// With KeepPrevious::yes (checkpoints) the order is
//   1. write + fsync "<path>.tmp"            kill here: <path> and <path>.prev untouched
//   2. rename "<path>"     -> "<path>.prev"  kill here: <path> missing, <path>.prev = last good
//   3. rename "<path>.tmp" -> "<path>"       kill here: <path> = new, <path>.prev = previous
//   4. fsync the directory (the renames survive a power cut, not only a kill)
// After step 2 alone there is no <path>; the checkpoint loader then falls back to <path>.prev,
// which is the last complete checkpoint, so no state between 1 and 4 is unrecoverable.
// <path>.tmp is never trusted by a reader: it may be the remains of an interrupted step 1.
#pragma once
#include <functional>
#include <string>

#include "io/hdf5_file.hpp"

namespace sheardem::io {

enum class KeepPrevious { no, yes };

std::string tmp_path(const std::string& path);   // "<path>.tmp"
std::string prev_path(const std::string& path);  // "<path>.prev"

// Creates "<path>.tmp", lets fill() write into it, then commits as above. If fill() (or the
// commit) throws, the temporary file is removed, the exception propagates, and <path> and
// <path>.prev are exactly as before.
void write_hdf5_atomically(const std::string& path, const std::function<void(H5File&)>& fill,
                           KeepPrevious keep = KeepPrevious::no);

// The same for a text file (the XDMF sidecars).
void write_text_atomically(const std::string& path, const std::string& text);

}  // namespace sheardem::io
