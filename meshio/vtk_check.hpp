#pragma once
// Internal to meshio: VTK polydata from bytes (read_vtk.cpp), and the structural checks run
// on those bytes before VTK 9.1 sees them. No VTK header here: VTK stays inside read_vtk.cpp.
//
// Legacy .vtk (ASCII and binary), check_legacy_vtk: the file is walked as vtkPolyDataReader
// walks it (header, DATASET POLYDATA, POINTS, VERTICES/LINES/POLYGONS/TRIANGLE_STRIPS in the
// pre-5.0 layout or as OFFSETS/CONNECTIVITY, FIELD, POINT_DATA/CELL_DATA and every attribute
// and LOOKUP_TABLE in them): every count is bounded by the bytes present, every declared value
// must be there (a number of its type in ASCII, whole bytes in binary), every cell list must
// make exactly its cells, and every point index must be < the point count. VTK 9.1 crashed on
// truncated or inconsistent cell lists, allocated whatever a count said, and accepted truncated
// ASCII data silently. METADATA blocks (component names, information keys: nothing meshlit
// uses) are checked in the layout vtkDataWriter writes (COMPONENT_NAMES and a line a
// component, INFORMATION n and n NAME/LOCATION + DATA keys, an empty line) and cut out of what
// VTK reads, since what VTK consumes there depends on its key registry.
//
// XML .vtp, check_vtp: elements nested more than 64 deep are refused (VTK's XML reader recurses
// over the tree: 150000 levels overflowed its stack). Every DataArray is located (inline ASCII,
// inline base64, appended raw or base64; zlib-compressed or not), those of a Piece and FieldData's
// alike, and its declared size (the Piece's counts, or a FieldData array's NumberOfTuples) must
// be backed by the bytes present; cell offsets are decoded and must rise from 0 to the
// connectivity's length, the last one exactly it; a String array must hold exactly its count of
// 0-ended strings; a DOCTYPE, or a reference (&...;) in an array's data, is refused. VTK 9.1 read past short base64 blocks (inventing faces), allocated whatever
// NumberOfPoints or NumberOfTuples said, dropped connectivity past the last offset without a
// word, and crashed on String arrays of another count.
//
// Both also refuse a file whose counts would need more than 80% of the available memory.

#include <string>

#include "meshio/builder.hpp"

namespace meshlit::detail {

// Throws InputError (file `path`) when the legacy file's structure is not backed by its bytes;
// returns the bytes VTK is to read (the file without its METADATA blocks).
std::string check_legacy_vtk(const std::string& bytes, const std::string& path);

// Throws InputError when a .vtp's arrays are not backed by its bytes, or when a later piece's
// PointData or CellData arrays are not the first piece's (name, type and components, in order).
// Returns the bytes VTK is to read when they differ from the file's: an empty PointData put into
// each piece that has CellData but no PointData (VTK 9.1 crashes there on a CellData error);
// an empty string when the file is read as it is.
std::string check_vtp(const std::string& bytes, const std::string& path);

// The polydata in `bytes` (XML if `xml`, else legacy) into `b`, after the check; b.finish()
// is the caller's.
void read_vtk_bytes(const std::string& bytes, bool xml, MeshBuilder& b);

}  // namespace meshlit::detail
