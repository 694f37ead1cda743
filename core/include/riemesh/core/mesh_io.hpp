#pragma once
/// \file mesh_io.hpp
/// Triangle-mesh files, chosen by extension.
///
/// | extension        | read | write | notes |
/// | ---------------- | ---- | ----- | ----- |
/// | `.node` / `.ele` | yes  | yes   | Triangle: `NAME.node` or `NAME.ele` means the pair (plus `NAME.edge` for constrained edges when present). Per-vertex attributes are `.node` attributes, vertex markers the `.node` marker column, edge markers the `.edge` marker column. 6-node `.ele` triangles keep their 3 corners; the first `.ele` triangle attribute is TriMesh::triangleAttributes (a domain's regional attribute; written when present), further ones are dropped. |
/// | `.msh`           | yes  | yes   | gmsh 4.1 ASCII: nodes on surface entity 1, triangles (type 2) on one surface entity per triangle attribute (physical tag: the attribute when it is a positive integer, else its rank; one untagged surface without attributes) and constrained edges as lines (type 1) on curve entity `marker`, physical tag `marker` (markers < 1 go to entity 1); vertex attributes as `$NodeData` (one view with 1, 3 or 9 components, else one view per attribute). Reading accepts triangles (2, 9), lines (1, 8) and points (15); z must be 0; when every triangle is clockwise all are flipped. |
/// | `.mesh`          | yes  | yes   | MEDIT ASCII (MMG, FreeFem++): `Vertices` (reference = vertex marker), `Edges` (constrained edges, reference = marker), `Triangles` (reference = triangle attribute; non-integral attributes are written by rank from 1); 1-based; `Dimension 3` is read when every z is 0; `Corners`, `Required*` and `Ridges` are skipped, other sections refused. Vertex attributes are not stored (a metric goes to a `.sol`, see metric_io.hpp). |
/// | `.vtk`           | no   | yes   | VTK legacy ASCII UNSTRUCTURED_GRID (opens in ParaView): triangles, then constrained edges as lines (cell data `edge_marker`, 0 on triangles; triangle attributes as cell data `region`, 0 on lines), attributes as POINT_DATA (one array of 1-4 components, else one scalar array per attribute), vertex markers as an int array. |
/// | `.obj`           | no   | yes   | Wavefront: `v x y 0`, 1-based `f a b c`. With exactly 3 attributes all in [0,1] (or all in [0,255], divided by 255) they are written as the common `v x y z r g b` colour extension. |
/// | `.svg`           | no   | yes   | see svg.hpp |
///
/// Readers check counts and indices ("mesh.ele:7: triangle 5 uses vertex 12; the file has 10 vertices")
/// and then the mesh itself (orientation, manifoldness; unused vertices are allowed). With
/// MeshReadOptions::validate = false they check only the syntax and keep a structurally broken
/// mesh for diagnosis (checkMesh). All writers are atomic.

#include "riemesh/core/svg.hpp"
#include "riemesh/core/trimesh.hpp"

#include <istream>
#include <ostream>
#include <string>

namespace riemesh::core {

enum class MeshFormat { Triangle, Gmsh, Medit, Vtk, Obj, Svg };

struct MeshWriteOptions {
    SvgOptions svg;                      ///< for `.svg`
    bool objColours = true;              ///< `.obj`: write 3 attributes as vertex colours when they fit
    std::string title = "riemesh mesh";  ///< `.vtk` title line / `.msh` comment
};

struct MeshReadOptions {
    /// true: throw InputError for triangle indices out of range (`.ele`) or undefined node tags
    /// (`.msh`), and for a mesh that fails checkMesh (unused vertices allowed).
    /// false: keep such triangles as they are, an out-of-range or undefined corner as index -1
    /// (`.msh`) or its file number minus the first number (`.ele`), so checkMesh can count them.
    /// Malformed syntax (bad numbers, wrong field counts, truncation, bad constrained edges or
    /// node data) throws InputError either way, with file and line.
    bool validate = true;
};

/// Format of `path` from its extension; throws InputError listing the supported extensions.
MeshFormat meshFormatOf(const std::string& path);

/// Reads a mesh (`.node`/`.ele` pair, `.msh` or `.mesh`).
TriMesh readMesh(const std::string& path, const MeshReadOptions& options = {});
/// Writes a mesh in the format of the extension, atomically (a `.node`/`.ele`/`.edge` set is
/// renamed into place only when all parts were written).
void writeMesh(const std::string& path, const TriMesh& mesh, const MeshWriteOptions& options = {});

/// Triangle `.node` + `.ele` (+ optional `.edge`) from streams; sources name them in messages.
TriMesh parseTriangleMesh(std::istream& node, const std::string& nodeSource, std::istream& ele,
                          const std::string& eleSource, std::istream* edge = nullptr,
                          const std::string& edgeSource = "", const MeshReadOptions& options = {});
/// gmsh 4.1 ASCII from a stream.
TriMesh parseGmsh(std::istream& in, const std::string& source, const MeshReadOptions& options = {});
/// MEDIT `.mesh` (ASCII) from a stream.
TriMesh parseMedit(std::istream& in, const std::string& source, const MeshReadOptions& options = {});

void writeTriangleNode(std::ostream& out, const TriMesh& mesh);
void writeTriangleEle(std::ostream& out, const TriMesh& mesh);
void writeTriangleEdge(std::ostream& out, const TriMesh& mesh);
void writeGmsh(std::ostream& out, const TriMesh& mesh, const MeshWriteOptions& options = {});
/// MEDIT `.mesh` (ASCII, version 2).
void writeMedit(std::ostream& out, const TriMesh& mesh);
void writeVtk(std::ostream& out, const TriMesh& mesh, const MeshWriteOptions& options = {});
void writeObj(std::ostream& out, const TriMesh& mesh, const MeshWriteOptions& options = {});

}  // namespace riemesh::core
