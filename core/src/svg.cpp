#include "riemesh/core/svg.hpp"

#include "riemesh/core/metric_svg.hpp"

#include "riemesh/core/atomic_file.hpp"
#include "riemesh/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <cctype>
#include <charconv>

namespace riemesh::core {

namespace {

/// Appends v with three decimals, the digits of printf's "%.3f" (std::to_chars rounds the
/// same way), without a format string to parse.
void appendFixed3(std::string& out, double v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 3);
    out.append(buf, r.ptr);
}

/// Maps physical coordinates into the pixel viewBox.
struct Frame {
    Point2 lo{0, 0};
    double scale = 1, width = 0, height = 0, margin = 0;
    bool yUp = true;

    Frame(const std::vector<Point2>& pts, const SvgOptions& o) : margin(o.marginPx), yUp(o.yUp) {
        if (!(o.widthPx > 2 * o.marginPx) || !std::isfinite(o.widthPx) || !(o.marginPx >= 0))
            throw InputError("svg: widthPx must exceed twice marginPx");
        Point2 hi = lo;
        if (!pts.empty()) lo = hi = pts.front();
        for (const Point2& p : pts) {
            lo = lo.cwiseMin(p);
            hi = hi.cwiseMax(p);
        }
        const Point2 ext = hi - lo;
        const double span = std::max(ext.x(), ext.y());
        scale = span > 0 ? (o.widthPx - 2 * margin) / (ext.x() > 0 ? ext.x() : span) : 1;
        width = o.widthPx;
        height = ext.y() * scale + 2 * margin;
    }
    double x(const Point2& p) const { return margin + (p.x() - lo.x()) * scale; }
    double y(const Point2& p) const {
        return yUp ? height - margin - (p.y() - lo.y()) * scale : margin + (p.y() - lo.y()) * scale;
    }
    /// Appends "x,y" of p in the viewBox.
    void appendXy(std::string& out, const Point2& p) const {
        appendFixed3(out, x(p));
        out += ',';
        appendFixed3(out, y(p));
    }
    std::string xy(const Point2& p) const {
        std::string s;
        appendXy(s, p);
        return s;
    }
};

/// Colours go into attributes verbatim, so only plain CSS tokens are allowed.
const std::string& checkedColour(const std::string& c) {
    if (c.empty() || c.size() > 64 || !std::all_of(c.begin(), c.end(), [](char ch) {
            return std::isalnum((unsigned char)ch) || ch == '#' || ch == '(' || ch == ')' || ch == ',' || ch == '.' ||
                   ch == '%' || ch == ' ' || ch == '-';
        }))
        throw InputError("svg: invalid colour '" + c + "'");
    return c;
}

std::string num(double v) {
    std::string s;
    appendFixed3(s, v);
    return s;
}

void header(std::ostream& out, const Frame& f) {
    out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
        << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << num(f.width) << "\" height=\"" << num(f.height)
        << "\" viewBox=\"0 0 " << num(f.width) << " " << num(f.height) << "\">\n";
}

void dots(std::ostream& out, const Frame& f, const std::vector<Point2>& pts, const SvgOptions& o) {
    if (o.vertexRadiusPx <= 0) return;
    out << "<g fill=\"" << checkedColour(o.stroke) << "\">\n";
    for (const Point2& p : pts)
        out << "<circle cx=\"" << num(f.x(p)) << "\" cy=\"" << num(f.y(p)) << "\" r=\"" << num(o.vertexRadiusPx)
            << "\"/>\n";
    out << "</g>\n";
}

/// Checks the mesh and writes the header, its triangles and its constrained edges.
Frame meshBody(std::ostream& out, const TriMesh& mesh, const SvgOptions& o) {
    if (!o.triangleFill.empty() && o.triangleFill.size() != mesh.triangles.size())
        throw InputError("svg: " + std::to_string(o.triangleFill.size()) + " triangle colours for " +
                         std::to_string(mesh.triangles.size()) + " triangles");
    const int n = int(mesh.vertices.size());
    for (const auto& t : mesh.triangles)
        for (int v : t)
            if (v < 0 || v >= n)
                throw InputError("svg: triangle uses vertex " + std::to_string(v) + " of " + std::to_string(n));
    const Frame f(mesh.vertices, o);
    header(out, f);
    out << "<g stroke=\"" << checkedColour(o.stroke) << "\" stroke-width=\"" << num(o.strokeWidthPx)
        << "\" stroke-linejoin=\"round\" fill=\"" << checkedColour(o.fill) << "\">\n";
    std::string line;  // one polygon, written at once
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const auto& tri = mesh.triangles[t];
        line = "<polygon points=\"";
        for (int j = 0; j < 3; ++j) {
            if (j) line += ' ';
            f.appendXy(line, mesh.vertices[std::size_t(tri[std::size_t(j)])]);
        }
        line += '"';
        if (!o.triangleFill.empty()) line.append(" fill=\"").append(checkedColour(o.triangleFill[t])).append("\"");
        line += "/>\n";
        out.write(line.data(), std::streamsize(line.size()));
    }
    out << "</g>\n";
    if (!mesh.edges.empty()) {
        out << "<g stroke=\"" << checkedColour(o.stroke) << "\" stroke-width=\"" << num(2 * o.strokeWidthPx)
            << "\" stroke-linecap=\"round\">\n";
        for (const auto& e : mesh.edges) {
            if (e.a < 0 || e.a >= n || e.b < 0 || e.b >= n) continue;
            const Point2 &a = mesh.vertices[std::size_t(e.a)], &b = mesh.vertices[std::size_t(e.b)];
            out << "<line x1=\"" << num(f.x(a)) << "\" y1=\"" << num(f.y(a)) << "\" x2=\"" << num(f.x(b)) << "\" y2=\""
                << num(f.y(b)) << "\"/>\n";
        }
        out << "</g>\n";
    }
    return f;
}

}  // namespace

void writeSvg(std::ostream& out, const TriMesh& mesh, const SvgOptions& o) {
    const Frame f = meshBody(out, mesh, o);
    dots(out, f, mesh.vertices, o);
    out << "</svg>\n";
}

void writeMetricSvg(std::ostream& out, const MeshMetric& metric, const MetricSvgOptions& o) {
    if (!(o.ellipseScale > 0) || !std::isfinite(o.ellipseScale) || o.maxEllipses == 0)
        throw InputError("svg: ellipseScale must be positive and maxEllipses at least 1");
    const TriMesh& mesh = metric.mesh();
    const Frame f = meshBody(out, mesh, o.mesh);
    const std::size_t n = mesh.vertices.size(), step = (n + o.maxEllipses - 1) / o.maxEllipses;
    out << "<g fill=\"none\" stroke=\"" << checkedColour(o.ellipseStroke) << "\" stroke-width=\""
        << num(o.ellipseStrokeWidthPx) << "\">\n";
    for (std::size_t v = 0; v < n; v += step) {
        const TensorEigen e = metric.vertex(v).eigen();
        const Point2& p = mesh.vertices[v];
        // Semi-axis 1/sqrt(l1) along e1 and 1/sqrt(l2) across; SVG angles turn clockwise when +y is up.
        const double deg = (o.mesh.yUp ? -1 : 1) * e.angleRad * 180 / M_PI;
        out << "<ellipse cx=\"" << num(f.x(p)) << "\" cy=\"" << num(f.y(p)) << "\" rx=\""
            << num(o.ellipseScale * f.scale / std::sqrt(e.l1)) << "\" ry=\""
            << num(o.ellipseScale * f.scale / std::sqrt(e.l2)) << "\" transform=\"rotate(" << num(deg) << " "
            << num(f.x(p)) << " " << num(f.y(p)) << ")\"/>\n";
    }
    out << "</g>\n";
    dots(out, f, mesh.vertices, o.mesh);
    out << "</svg>\n";
}

void writeMetricSvg(const std::string& path, const MeshMetric& metric, const MetricSvgOptions& o) {
    writeFileAtomically(path, [&](std::ostream& out) { writeMetricSvg(out, metric, o); });
}

void writeDomainSvg(std::ostream& out, const Domain& domain, const SvgOptions& o) {
    const Frame f(domain.vertices(), o);
    auto loopPath = [&](const DomainLoop& l) {
        std::string d = "M";
        for (int v : l.vertices) {
            d += ' ';
            f.appendXy(d, domain.vertices()[std::size_t(v)]);
        }
        return d + " Z";
    };
    header(out, f);
    std::string all;
    for (const auto& l : domain.loops()) all += loopPath(l) + " ";
    out << "<path d=\"" << all << "\" fill=\"" << checkedColour(o.domainFill)
        << "\" fill-rule=\"evenodd\" stroke=\"none\"/>\n";
    out << "<g fill=\"" << checkedColour(o.holeFill) << "\" stroke=\"none\">\n";
    for (const auto& l : domain.loops())
        if (l.hole) out << "<path d=\"" << loopPath(l) << "\"/>\n";
    out << "</g>\n<g fill=\"none\" stroke=\"" << checkedColour(o.stroke) << "\" stroke-width=\""
        << num(std::max(1.0, 2 * o.strokeWidthPx)) << "\" stroke-linejoin=\"round\">\n";
    for (const auto& l : domain.loops()) out << "<path d=\"" << loopPath(l) << "\"/>\n";
    // Interfaces and open polylines (the segments with the domain on both sides).
    for (std::size_t s = 0; s < domain.segments().size(); ++s)
        if (domain.segmentKind(s) != SegmentKind::Boundary)
            out << "<path d=\"M " << f.xy(domain.vertices()[std::size_t(domain.segments()[s].a)]) << " L "
                << f.xy(domain.vertices()[std::size_t(domain.segments()[s].b)]) << "\"/>\n";
    out << "</g>\n<g stroke=\"#c0392b\" stroke-width=\"1.5\">\n";
    for (const Point2& h : domain.data().holes) {
        const double x = f.x(h), y = f.y(h);
        out << "<path d=\"M " << num(x - 4) << "," << num(y - 4) << " L " << num(x + 4) << "," << num(y + 4) << " M "
            << num(x - 4) << "," << num(y + 4) << " L " << num(x + 4) << "," << num(y - 4) << "\"/>\n";
    }
    out << "</g>\n";
    dots(out, f, domain.vertices(), o);
    out << "</svg>\n";
}

void writeSvg(const std::string& path, const TriMesh& mesh, const SvgOptions& o) {
    writeFileAtomically(path, [&](std::ostream& out) { writeSvg(out, mesh, o); });
}

void writeDomainSvg(const std::string& path, const Domain& domain, const SvgOptions& o) {
    writeFileAtomically(path, [&](std::ostream& out) { writeDomainSvg(out, domain, o); });
}

}  // namespace riemesh::core
