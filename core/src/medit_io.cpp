// MEDIT .mesh (the mesh format of MMG, FreeFem++ and medit) and its .sol companion.

#include "riemesh/core/mesh_io.hpp"
#include "riemesh/core/metric_io.hpp"

#include "medit_tokens.hpp"
#include "mesh_io_detail.hpp"
#include "text_records.hpp"

#include <algorithm>
#include <cctype>
#include <climits>
#include <cmath>
#include <map>

namespace riemesh::core {

namespace detail {

std::string lowerCase(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return s;
}

std::string MeditTokens::next() {
    std::string tok;
    int c = 0;
    while ((c = in_.get()) != EOF) {
        if (c == '\n') ++current_;
        if (c == '#') {
            while ((c = in_.get()) != EOF && c != '\n') {}
            if (c == '\n') ++current_;
            continue;
        }
        if (!std::isspace(c)) break;
    }
    if (c == EOF) return tok;
    line_ = current_;
    tok.push_back(char(c));
    while ((c = in_.peek()) != EOF && !std::isspace(c) && c != '#') {
        tok.push_back(char(in_.get()));
        if (tok.size() > 4096) fail("token longer than 4096 characters");
    }
    return tok;
}

std::string MeditTokens::need(const std::string& expected) {
    std::string tok = next();
    if (tok.empty()) fail("unexpected end of file; expected " + expected);
    return tok;
}

double MeditTokens::real(const std::string& what) {
    const std::string tok = need(what);
    try {
        std::size_t used = 0;
        const double v = std::stod(tok, &used);
        if (used == tok.size()) {
            if (!std::isfinite(v)) fail(what + " must be finite, got " + quoteToken(tok));
            return v;
        }
    } catch (const std::logic_error&) {}
    fail("expected " + what + " (a number), got " + quoteToken(tok));
}

long MeditTokens::integer(const std::string& what, long lo, long hi) {
    const std::string tok = need(what);
    long v = 0;
    try {
        std::size_t used = 0;
        v = std::stol(tok, &used);
        if (used != tok.size()) throw std::invalid_argument(tok);
    } catch (const std::logic_error&) {
        fail("expected " + what + " (an integer), got " + quoteToken(tok));
    }
    if (v < lo || v > hi)
        fail(what + " must be from " + std::to_string(lo) + " to " + std::to_string(hi) + ", got " + std::to_string(v));
    return v;
}

int readMeditHeader(MeditTokens& t) {
    if (lowerCase(t.need("MeshVersionFormatted")) != "meshversionformatted")
        t.fail("expected MeshVersionFormatted (an ASCII MEDIT file); binary .meshb/.solb files are not supported");
    t.integer("the format version", 1, 2);
    if (lowerCase(t.need("Dimension")) != "dimension") t.fail("expected Dimension");
    const int dim = int(t.integer("the dimension", 2, 3));
    return dim;
}

}  // namespace detail

namespace {

using detail::lowerCase;
using detail::MeditTokens;

constexpr long kMaxCount = 100000000;

/// A 1-based vertex number to a 0-based index; out of range fails (validate) or gives -1.
int meditCorner(const MeditTokens& t, long v, std::size_t nv, bool validate, const char* item, long num) {
    if (v >= 1 && v <= long(nv)) return int(v - 1);
    if (validate)
        t.fail(std::string(item) + " " + std::to_string(num) + " uses vertex " + std::to_string(v) + "; the file has " +
               std::to_string(nv) + " vertices (numbered from 1)");
    return -1;
}

void readVertices(MeditTokens& t, TriMesh& m, int dim) {
    if (!m.vertices.empty()) t.fail("a second Vertices section");
    const long n = t.integer("the number of vertices", 0, kMaxCount);
    std::vector<int> refs;
    for (long i = 0; i < n; ++i) {
        const std::string v = "vertex " + std::to_string(i + 1) + " of " + std::to_string(n);
        const double x = t.real("x of " + v), y = t.real("y of " + v);
        if (dim == 3 && t.real("z of " + v) != 0) t.fail(v + " has z != 0; only planar meshes are supported");
        refs.push_back(int(t.integer("reference of " + v, INT_MIN, INT_MAX)));
        m.vertices.push_back({x, y});
    }
    if (std::any_of(refs.begin(), refs.end(), [](int r) { return r != 0; })) m.vertexMarkers = refs;
}

void readCells(MeditTokens& t, TriMesh& m, int corners, bool validate, std::vector<double>& triRefs) {
    const char* item = corners == 3 ? "triangle" : "edge";
    if (m.vertices.empty() && corners == 3) t.fail("Triangles before Vertices");
    const long n = t.integer(std::string("the number of ") + item + "s", 0, kMaxCount);
    for (long i = 0; i < n; ++i) {
        const std::string what = std::string(item) + " " + std::to_string(i + 1) + " of " + std::to_string(n);
        std::array<int, 3> c{};
        for (int k = 0; k < corners; ++k)
            c[k] = meditCorner(t, t.integer("vertex number of " + what, LONG_MIN, LONG_MAX), m.vertices.size(),
                               validate || corners == 2, item, i + 1);
        const long ref = t.integer("reference of " + what, INT_MIN, INT_MAX);
        if (corners == 3) {
            m.triangles.push_back(c);
            triRefs.push_back(double(ref));
        } else {
            if (c[0] == c[1]) t.fail(what + " joins vertex " + std::to_string(c[0] + 1) + " to itself");
            m.edges.push_back({c[0], c[1], int(ref)});
        }
    }
}

/// Sections that hold a count and that many integers (vertex or edge numbers): skipped.
bool isIndexList(const std::string& key) {
    static const char* kLists[] = {"corners", "requiredvertices", "ridges", "requirededges", "requiredtriangles"};
    return std::any_of(std::begin(kLists), std::end(kLists), [&](const char* k) { return key == k; });
}

}  // namespace

TriMesh parseMedit(std::istream& in, const std::string& source, const MeshReadOptions& options) {
    MeditTokens t(in, source);
    const int dim = detail::readMeditHeader(t);
    TriMesh m;
    std::vector<double> triRefs;
    bool haveVertices = false;
    for (std::string tok = t.next(); !tok.empty(); tok = t.next()) {
        const std::string key = lowerCase(tok);
        if (key == "end") break;
        if (key == "vertices") {
            readVertices(t, m, dim);
            haveVertices = true;
        } else if (key == "edges" || key == "triangles") {
            if (!haveVertices) t.fail(tok + " before Vertices");
            readCells(t, m, key == "edges" ? 2 : 3, options.validate, triRefs);
        } else if (isIndexList(key)) {
            const long n = t.integer("the number of entries of " + tok, 0, kMaxCount);
            for (long i = 0; i < n; ++i) t.integer("an entry of " + tok, LONG_MIN, LONG_MAX);
        } else {
            t.fail("section " + detail::quoteToken(tok) +
                   " is not supported (riemesh reads Vertices, Edges and Triangles, and skips Corners, "
                   "RequiredVertices, Ridges, RequiredEdges and RequiredTriangles)");
        }
    }
    if (!haveVertices) t.fail("no Vertices section");
    if (std::any_of(triRefs.begin(), triRefs.end(), [](double r) { return r != 0; })) m.triangleAttributes = triRefs;
    detail::checkReadMesh(m, source, options);
    return m;
}

void writeMedit(std::ostream& out, const TriMesh& m) {
    detail::requireWritable(m, "mesh");
    out << "MeshVersionFormatted 2\nDimension 2\n\nVertices\n" << m.vertices.size() << "\n";
    for (std::size_t v = 0; v < m.vertices.size(); ++v)
        out << detail::formatDouble(m.vertices[v].x()) << " " << detail::formatDouble(m.vertices[v].y()) << " "
            << (m.vertexMarkers.empty() ? 0 : m.vertexMarkers[v]) << "\n";
    if (!m.edges.empty()) {
        out << "\nEdges\n" << m.edges.size() << "\n";
        for (const ConstrainedEdge& e : m.edges) out << e.a + 1 << " " << e.b + 1 << " " << e.marker << "\n";
    }
    // References are integers: integral triangle attributes are written as they are, others by rank.
    const bool integral = std::all_of(m.triangleAttributes.begin(), m.triangleAttributes.end(),
                                      [](double a) { return a == std::floor(a) && std::abs(a) < 2e9; });
    std::map<double, int> rank;
    for (double a : m.triangleAttributes) rank.emplace(a, 0);
    int next = 1;
    for (auto& [a, r] : rank) r = next++;
    out << "\nTriangles\n" << m.triangles.size() << "\n";
    for (std::size_t i = 0; i < m.triangles.size(); ++i) {
        const auto& c = m.triangles[i];
        long ref = 0;
        if (!m.triangleAttributes.empty())
            ref = integral ? long(m.triangleAttributes[i]) : rank.at(m.triangleAttributes[i]);
        out << c[0] + 1 << " " << c[1] + 1 << " " << c[2] + 1 << " " << ref << "\n";
    }
    out << "\nEnd\n";
}

std::vector<Tensor2> parseSol(std::istream& in, const std::string& source, std::size_t vertexCount) {
    MeditTokens t(in, source);
    if (detail::readMeditHeader(t) != 2) t.fail("Dimension must be 2 for a planar metric, got 3");
    std::string tok = t.need("SolAtVertices");
    if (lowerCase(tok) != "solatvertices")
        t.fail("expected SolAtVertices, got " + detail::quoteToken(tok) + " (only vertex solutions are supported)");
    const long n = t.integer("the number of vertices", 0, kMaxCount);
    if (std::size_t(n) != vertexCount)
        t.fail("the solution has " + std::to_string(n) + " values, the mesh has " + std::to_string(vertexCount) +
               " vertices");
    if (t.integer("the number of solutions", 1, 1000) != 1) t.fail("a metric file holds exactly 1 solution per vertex");
    const long type = t.integer("the solution type", 1, 3);
    if (type == 2) t.fail("solution type 2 (vector) is not a metric; expected 1 (scalar size) or 3 (tensor)");
    std::vector<Tensor2> tensors;
    tensors.reserve(vertexCount);
    for (long i = 0; i < n; ++i) {
        const std::string v = "vertex " + std::to_string(i + 1);
        Tensor2 m;
        if (type == 1) {
            const double h = t.real("the size at " + v);
            if (!(h > 0)) t.fail("the size at " + v + " must be positive, got " + detail::formatDouble(h));
            m = Tensor2::isotropic(1.0 / h);
        } else {
            m.m11 = t.real("m11 at " + v);
            m.m12 = t.real("m12 at " + v);
            m.m22 = t.real("m22 at " + v);
            if (!m.isSPD())
                t.fail("the tensor (" + detail::formatDouble(m.m11) + ", " + detail::formatDouble(m.m12) + ", " +
                       detail::formatDouble(m.m22) + ") at " + v + " is not positive definite");
        }
        tensors.push_back(m);
    }
    tok = t.next();
    if (!tok.empty() && lowerCase(tok) != "end")
        t.fail("expected End after the values, got " + detail::quoteToken(tok));
    return tensors;
}

void writeSol(std::ostream& out, const std::vector<Tensor2>& tensors) {
    out << "MeshVersionFormatted 2\nDimension 2\n\nSolAtVertices\n" << tensors.size() << "\n1 3\n";
    for (const Tensor2& m : tensors)
        out << detail::formatDouble(m.m11) << " " << detail::formatDouble(m.m12) << " " << detail::formatDouble(m.m22)
            << "\n";
    out << "\nEnd\n";
}

}  // namespace riemesh::core
