#pragma once
/// \file domain.hpp
/// Planar domains bounded by closed polylines, read from and written to Triangle `.poly` files.
///
/// A domain is given by vertices and segments (with Triangle boundary markers), hole points and
/// optional regional attributes. Every vertex must be used by exactly two segments, so the
/// segments form simple closed loops that neither cross nor touch. Loops nest: a loop inside an
/// even number of other loops (0, 2, ...) is an outer boundary, one inside an odd number is a
/// hole; a point is in the domain when it is inside an odd number of loops (even-odd rule).
/// Hole points, as Triangle uses them, must lie in a hole; region points must lie in the domain.
///
/// `.poly` format (Triangle): `<#vertices> <2> <#attributes> <#markers 0|1>`, one line per vertex
/// `<#> <x> <y> [attributes] [marker]`; `<#segments> <#markers 0|1>`, lines `<#> <a> <b> [marker]`;
/// `<#holes>`, lines `<#> <x> <y>`; optionally `<#regions>`, lines `<#> <x> <y> <attribute> [<max area>]`.
/// `#` starts a comment. Numbering starts at 0 or 1 (taken from the first vertex) and applies to
/// segment endpoints. A `.poly` with 0 vertices takes them from the `.node` file of the same name.

#include "riemesh/core/grid.hpp"
#include "riemesh/core/point.hpp"

#include <cstdint>
#include <istream>
#include <string>
#include <vector>

namespace riemesh::core {

/// A boundary segment between two vertices (0-based indices).
struct DomainSegment {
    int a = 0, b = 0;
    int marker = 0;  ///< Triangle boundary marker (0 = none)
    bool operator==(const DomainSegment&) const = default;
};

/// A regional attribute / area constraint (Triangle's region list).
struct DomainRegion {
    Point2 point{0, 0};
    double attribute = 0;
    double maxArea = -1;  ///< maximum triangle area in physical units^2; negative = none
    bool operator==(const DomainRegion&) const = default;
};

/// Where each record came from, for error messages (empty vectors when built in code).
struct PolySourceLines {
    std::string source = "domain";  ///< file name used in messages
    std::string vertexSource;       ///< file holding the vertices when not `source` (a .node)
    std::vector<long> vertices, segments, holes, regions;
};

/// The raw contents of a `.poly` file, 0-based, not yet validated.
struct PolyData {
    std::vector<Point2> vertices;
    int attributeCount = 0;               ///< attributes per vertex
    std::vector<double> vertexAttributes; ///< row-major, attributeCount per vertex
    std::vector<int> vertexMarkers;       ///< empty, or one marker per vertex
    std::vector<DomainSegment> segments;
    bool segmentMarkers = false;          ///< write segment markers
    std::vector<Point2> holes;
    std::vector<DomainRegion> regions;
    int firstIndex = 0;                   ///< numbering used by the file (0 or 1); also used when writing
    PolySourceLines lines;
};

/// One closed boundary loop, oriented with the domain on its left (outer boundaries
/// counter-clockwise, holes clockwise). vertices.front() is not repeated at the end.
struct DomainLoop {
    std::vector<int> vertices;
    std::vector<int> segments;  ///< segments[k] joins vertices[k] and vertices[k+1 mod n]
    int depth = 0;              ///< number of other loops that contain this one
    bool hole = false;          ///< depth is odd
    double area = 0;            ///< enclosed area (positive), physical units^2
};

/// Axis-aligned bounding box.
struct Box2 {
    Point2 min{0, 0}, max{0, 0};
};

/// A validated domain with fast point-location queries.
class Domain {
public:
    Domain() = default;
    /// Validates the data (see the file comment) and builds loops; throws InputError naming
    /// the source, line and problem ("shape.poly:12: segment 7 uses vertex 40; ...").
    explicit Domain(PolyData data);

    const PolyData& data() const { return d_; }
    const std::vector<Point2>& vertices() const { return d_.vertices; }
    const std::vector<DomainSegment>& segments() const { return d_.segments; }
    const std::vector<DomainLoop>& loops() const { return loops_; }
    std::size_t holeCount() const;

    /// Area of the domain: outer boundaries minus holes, physical units^2.
    double area() const { return area_; }
    Box2 bounds() const { return box_; }
    /// Index and length of the shortest segment.
    std::pair<int, double> shortestSegment() const;
    /// Smallest angle between consecutive boundary segments measured inside the domain, in
    /// degrees, and the vertex where it occurs.
    std::pair<int, double> smallestAngleDeg() const;
    /// Interior angle at loop vertex k of loop l, degrees in (0, 360).
    double interiorAngleDeg(std::size_t loop, std::size_t k) const;
    /// True inside the domain (even-odd over all loops; boundary points go either way).
    bool contains(const Point2& p) const;
    /// Node mask on a grid: 1 where the node is in the domain. Scanline per row.
    Grid2<std::uint8_t> rasterize(const GridGeometry& grid) const;
    /// Number of loops that contain p, ignoring loop `exclude` (-1: none).
    int depthAt(const Point2& p, int exclude = -1) const;

private:
    void buildBands();
    void buildLoops();
    int depthAt(const Point2& p, int exclude, std::vector<char>& state, std::vector<int>& touched) const;
    template <class F>
    void forEachCrossing(double y, F&& f) const;

    PolyData d_;
    std::vector<DomainLoop> loops_;
    std::vector<int> loopOfSegment_;
    double area_ = 0;
    Box2 box_;
    double bandY0_ = 0, bandH_ = 1;
    std::vector<std::uint32_t> bandStart_, bandEdges_;  ///< CSR lists of segments per horizontal band
};

/// Parses `.poly` text. `nodeFile` supplies the vertices when the .poly lists 0 of them
/// (nullptr: such a file is an error). Throws InputError "source:line: ...".
PolyData parsePoly(std::istream& in, const std::string& source, std::istream* nodeFile = nullptr,
                   const std::string& nodeSource = "");
/// Reads and validates a `.poly` file (and its `.node` file when the .poly has 0 vertices).
Domain readPoly(const std::string& path);
/// Writes `.poly` text (vertices, segments, holes, regions) in data.firstIndex numbering.
void writePoly(std::ostream& out, const PolyData& data);
/// Writes a `.poly` file atomically.
void writePoly(const std::string& path, const PolyData& data);
inline void writePoly(const std::string& path, const Domain& domain) { writePoly(path, domain.data()); }

namespace detail {
/// Topology and crossing checks (CGAL exact predicates); throws InputError. Used by Domain.
void validatePolyTopology(const PolyData& d);
void validatePolyCrossings(const PolyData& d);
/// "source:line" (or "source") of record i of the given kind, for messages.
std::string polyWhere(const PolySourceLines& l, char kind, std::size_t i);
}  // namespace detail

}  // namespace riemesh::core
