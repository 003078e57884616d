#pragma once
// What the readers will read: caps far beyond any real input, checked before a byte is parsed,
// and counts read from a file checked against the bytes that could hold them before anything
// is allocated or indexed with them. A file that lies about its size is refused, with its size
// or count and the cap, instead of being believed.

#include <cstdint>
#include <string>

namespace myofem::io {

/// A mesh file (Gmsh, TetGen .node/.ele, VTU) larger than this is refused unread: about 50
/// bytes of ASCII per tetrahedron puts 512 MiB near 10 million tetrahedra, twenty times the
/// finest mesh the solvers are measured on (refine 4, 456 192 tets).
inline constexpr std::uintmax_t kMaxMeshFileBytes = std::uintmax_t{512} << 20;

/// An EMG recording file larger than this is refused unread: 8 GiB of CSV is about 700 million
/// samples, past kMaxRecordingSamples.
inline constexpr std::uintmax_t kMaxRecordingFileBytes = std::uintmax_t{8} << 30;

/// Samples (all channels) a recording may hold: every sample is kept in memory as a double,
/// so 5e8 is 4 GB, 64 channels at 2 kHz for 65 minutes. Longer sessions are recorded and
/// replayed in parts.
inline constexpr std::int64_t kMaxRecordingSamples = 500'000'000;

/// Channels a recording may have: the largest high-density EMG grids have 256-512 electrodes.
inline constexpr int kMaxRecordingChannels = 1024;

/// The size of `path` in bytes, after checking that it exists, is a regular file and is no
/// larger than `cap`. `kind` names what the file should be ("mesh", "EMG recording").
/// @throws std::runtime_error "FILE: cannot open for reading", "FILE: not a regular file" or
///   "FILE: N bytes: larger than any KIND (at most CAP)".
std::uintmax_t checked_file_size(const std::string& path, std::uintmax_t cap, const char* kind);

/// Refuses `count` entries ("the node count") read at `where` ("FILE:LINE") unless it is >= 0
/// and `file_bytes` could hold that many entries of at least `min_entry_bytes` each: checked
/// before the count sizes an allocation or a loop.
/// @throws std::runtime_error "WHERE: the node count 2000000000 cannot be: the file's 1234
///   bytes hold at most 617 (each takes 2 bytes or more)".
void check_count_fits(long long count, const char* what, std::uintmax_t file_bytes,
                      int min_entry_bytes, const std::string& where);

}  // namespace myofem::io
