#pragma once
// Fiber polylines as CSV: a header `fiber,x,y,z` (optionally `,share`), then one row per point,
// fibers numbered from 0 with their points in order, origin end first. Coordinates in the mesh
// file's units (scaled with it); `share` is the fiber's part of F0 (its rows repeat it).

#include <string>

#include "mesh/fiber_layout.hpp"

namespace myofem::io {

/// Reads fibers, multiplying coordinates by `scale` (m per file unit). Without a share column
/// every fiber gets F0 / count (FiberLayout::force_share empty); with one, the shares are
/// normalised to sum to 1.
/// @throws std::runtime_error "FILE:LINE: what" for a bad header, a cell that is not a number,
///   a non-finite coordinate, fibers out of order, a fiber of fewer than 2 points, a share <= 0.
FiberLayout read_fiber_csv(const std::string& path, double scale = 1.0);

/// Writes `fibers` (m) in the mesh file's units, each coordinate divided by `scale` (m per file
/// unit, the mesh.scale the reader multiplies by), with 17 significant digits: read back with the
/// same scale they are the same points, exactly at scale 1 and within a rounding (1 ulp)
/// otherwise. The share column only when the layout has shares.
/// @throws std::runtime_error if it cannot write.
void write_fiber_csv(const std::string& path, const FiberLayout& fibers, double scale = 1.0);

}  // namespace myofem::io
