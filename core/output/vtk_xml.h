// VTK XML files written by hand (core/ does not depend on VTK), for ParaView and VTK readers:
// ImageData (.vti) for voxel grids and PolyData (.vtp) for triangle meshes.
//
// Format: VTK XML version 1.0, LittleEndian, header_type UInt64, every DataArray inline with
// format="binary" and no compression, i.e. base64 of [UInt64 payload byte count][payload]
// encoded as one stream. Values and points are Float32, triangle connectivity and offsets Int64.
// Files are written atomically (a temporary file in the same directory, then renamed), so a
// reader never sees half a file; a call that fails validation writes nothing.
#pragma once

#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/result.h"

namespace cs {

// One data array: `components` (1..9) floats per tuple. For ImageData cell arrays the tuples are
// the voxels in x-fastest order (x, then y, then z); for PolyData cell arrays one tuple per
// triangle, for point arrays one tuple per point. NaN and Inf values are data and are written
// as they are (bit-exact). Names must be non-empty, unique within one call's cell (or point)
// arrays and free of control characters; XML-special characters are escaped.
struct VtkArray {
    std::string name;
    int components = 1;
    std::vector<float> values;
};

// ImageData whose CELLS are the voxels: dims = voxels per axis (each >= 1); the grid has dims+1
// points per axis, written as WholeExtent = Piece Extent = "0 nx 0 ny 0 nz". origin = world
// position of the min corner of voxel (0,0,0), spacing = voxel size per axis, in metres (finite,
// spacing > 0). The first cell array is CellData's active Scalars (what ParaView colours by).
Status write_vti(const std::string& path, const std::array<int, 3>& dims, const glm::vec3& origin,
                 const glm::vec3& spacing, const std::vector<VtkArray>& cell_arrays);

// PolyData triangle mesh: points (finite xyz), triangles (3 point indices each, each < points.size()),
// cell arrays (one tuple per triangle) and point arrays (one tuple per point). The first cell array
// and the first point array are the active Scalars of CellData and PointData.
Status write_vtp(const std::string& path, const std::vector<glm::vec3>& points, const std::vector<uint32_t>& triangles,
                 const std::vector<VtkArray>& cell_arrays = {}, const std::vector<VtkArray>& point_arrays = {});

}  // namespace cs
