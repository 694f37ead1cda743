#include "riemesh/core/npy.hpp"

#include "riemesh/core/atomic_file.hpp"
#include "riemesh/core/error.hpp"

#include <bit>
#include <cctype>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <sstream>
#include <type_traits>

namespace riemesh::core {

static_assert(std::endian::native == std::endian::little, "the .npy code assumes a little-endian host");

namespace {

[[noreturn]] void fail(const std::string& source, const std::string& what) { throw InputError(source + ": " + what); }

/// Minimal parser for the header dict, e.g. {'descr': '<f8', 'fortran_order': False, 'shape': (3, 4), }
class HeaderParser {
public:
    HeaderParser(std::string_view text, const std::string& source) : s_(text), src_(source) {}

    void parse(std::string& descr, bool& fortran, std::vector<std::size_t>& shape) {
        bool haveDescr = false, haveFortran = false, haveShape = false;
        expect('{');
        while (true) {
            skipSpace();
            if (peek() == '}') break;
            const std::string key = str();
            expect(':');
            skipSpace();
            if (key == "descr")
                descr = str(), haveDescr = true;
            else if (key == "fortran_order")
                fortran = boolean(), haveFortran = true;
            else if (key == "shape")
                shape = tuple(), haveShape = true;
            else
                bad("unknown header key '" + key + "'");
            skipSpace();
            if (peek() == ',')
                ++i_;
            else if (peek() != '}')
                bad("expected ',' or '}'");
        }
        if (!haveDescr || !haveFortran || !haveShape) bad("the header must give 'descr', 'fortran_order' and 'shape'");
    }

private:
    [[noreturn]] void bad(const std::string& what) const {
        fail(src_, "malformed .npy header at byte " + std::to_string(i_) + ": " + what);
    }
    char peek() const { return i_ < s_.size() ? s_[i_] : '\0'; }
    void skipSpace() {
        while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
    }
    void expect(char c) {
        skipSpace();
        if (peek() != c) bad(std::string("expected '") + c + "'");
        ++i_;
    }
    std::string str() {
        skipSpace();
        const char q = peek();
        if (q != '\'' && q != '"') bad("expected a quoted string");
        const std::size_t end = s_.find(q, i_ + 1);
        if (end == std::string_view::npos || end - i_ > 64) bad("unterminated string");
        std::string r(s_.substr(i_ + 1, end - i_ - 1));
        i_ = end + 1;
        return r;
    }
    bool boolean() {
        if (s_.substr(i_, 4) == "True") return i_ += 4, true;
        if (s_.substr(i_, 5) == "False") return i_ += 5, false;
        bad("expected True or False");
    }
    std::vector<std::size_t> tuple() {
        expect('(');
        std::vector<std::size_t> dims;
        while (true) {
            skipSpace();
            if (peek() == ')') break;
            if (!std::isdigit(static_cast<unsigned char>(peek()))) bad("expected a dimension");
            std::size_t v = 0;
            while (std::isdigit(static_cast<unsigned char>(peek()))) {
                if (v > (std::numeric_limits<std::size_t>::max() - 9) / 10) bad("dimension too large");
                v = v * 10 + std::size_t(s_[i_++] - '0');
            }
            dims.push_back(v);
            if (dims.size() > 32) bad("too many dimensions");
            skipSpace();
            if (peek() == ',')
                ++i_;
            else if (peek() != ')')
                bad("expected ',' or ')'");
        }
        ++i_;
        return dims;
    }

    std::string_view s_;
    const std::string& src_;
    std::size_t i_ = 0;
};

struct TypeInfo {
    NpyType type;
    std::size_t bytes;
};

TypeInfo typeOf(const std::string& descr, const std::string& source) {
    if (descr == "<f8") return {NpyType::Float64, 8};
    if (descr == "<f4") return {NpyType::Float32, 4};
    if (descr == "<i4") return {NpyType::Int32, 4};
    if (descr == "|u1" || descr == "<u1") return {NpyType::UInt8, 1};
    if (!descr.empty() && descr[0] == '>')
        fail(source,
             "big-endian data ('" + descr + "') is not supported; save with arr.astype('<" + descr.substr(1) + "')");
    fail(source, "dtype '" + descr + "' is not supported; expected <f4, <f8, <i4 or |u1");
}

template <class T>
void decode(const char* p, std::size_t n, std::vector<double>& out) {
    out.resize(n);
    if constexpr (std::is_same_v<T, double> && std::endian::native == std::endian::little) {
        std::memcpy(out.data(), p, n * sizeof(double));  // <f8 on a little-endian host: the bytes as they are
        return;
    }
    for (std::size_t i = 0; i < n; ++i) {
        T v;
        std::memcpy(&v, p + i * sizeof(T), sizeof(T));
        out[i] = double(v);
    }
}

std::string shapeText(const std::vector<std::size_t>& shape) {
    std::string s = "(";
    for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
    return s + (shape.size() == 1 ? ",)" : ")");
}

}  // namespace

NpyArray parseNpy(std::string_view bytes, const std::string& source) {
    if (bytes.size() < 10 || bytes.substr(0, 6) != std::string_view("\x93NUMPY", 6))
        fail(source, "not a .npy file (the magic string \\x93NUMPY is missing)");
    const unsigned major = static_cast<unsigned char>(bytes[6]);
    if (major < 1 || major > 3) fail(source, ".npy format version " + std::to_string(major) + " is not supported");
    std::size_t headerLen = 0, start = 0;
    if (major == 1) {
        headerLen =
            std::size_t(static_cast<unsigned char>(bytes[8])) | std::size_t(static_cast<unsigned char>(bytes[9])) << 8;
        start = 10;
    } else {
        if (bytes.size() < 12) fail(source, "truncated .npy header");
        for (int k = 0; k < 4; ++k)
            headerLen |= std::size_t(static_cast<unsigned char>(bytes[8 + std::size_t(k)])) << (8 * k);
        start = 12;
    }
    if (headerLen > bytes.size() - start)
        fail(source, "truncated .npy header: it announces " + std::to_string(headerLen) + " bytes, the file has " +
                         std::to_string(bytes.size() - start));
    std::string descr;
    bool fortran = false;
    NpyArray a;
    HeaderParser(bytes.substr(start, headerLen), source).parse(descr, fortran, a.shape);
    if (fortran) fail(source, "Fortran-order arrays are not supported; save with np.ascontiguousarray(arr)");
    const TypeInfo ti = typeOf(descr, source);
    a.type = ti.type;
    std::size_t count = 1;
    for (std::size_t d : a.shape) {
        if (d != 0 && count > std::numeric_limits<std::size_t>::max() / 8 / d)
            fail(source, "array shape " + shapeText(a.shape) + " is too large");
        count *= d;
    }
    const std::size_t data = bytes.size() - start - headerLen;
    if (data != count * ti.bytes)
        fail(source, "the data holds " + std::to_string(data) + " bytes; shape " + shapeText(a.shape) + " of " + descr +
                         " needs " + std::to_string(count * ti.bytes) +
                         (data < count * ti.bytes ? " (truncated file)" : ""));
    const char* p = bytes.data() + start + headerLen;
    switch (ti.type) {
        case NpyType::Float64:
            decode<double>(p, count, a.values);
            break;
        case NpyType::Float32:
            decode<float>(p, count, a.values);
            break;
        case NpyType::Int32:
            decode<std::int32_t>(p, count, a.values);
            break;
        case NpyType::UInt8:
            decode<std::uint8_t>(p, count, a.values);
            break;
    }
    return a;
}

NpyArray readNpy(const std::string& path) {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in) throw InputError(path + ": cannot open file");
    // One read of the whole file (a character iterator costs about 10 ns a byte).
    const std::streamoff size = in.tellg();
    if (size < 0) throw InputError(path + ": read error");
    const std::unique_ptr<char[]> bytes(new char[std::size_t(size)]);  // not zeroed: read over at once
    in.seekg(0);
    if (!in.read(bytes.get(), size)) throw InputError(path + ": read error");
    return parseNpy(std::string_view(bytes.get(), std::size_t(size)), path);
}

namespace {

GridGeometry geometryOf(const NpyArray& a, const Point2& origin, double spacing, const std::string& source) {
    if (a.shape.size() < 2) fail(source, "expected an H x W or H x W x 3 array, got shape " + shapeText(a.shape));
    if (a.shape[0] == 0 || a.shape[1] == 0 || a.shape[0] > 1u << 30 || a.shape[1] > 1u << 30 ||
        a.shape[0] * a.shape[1] > (std::size_t(1) << 31))
        fail(source, "array shape " + shapeText(a.shape) + " is not a usable grid");
    GridGeometry g;
    g.height = int(a.shape[0]);
    g.width = int(a.shape[1]);
    g.origin = origin;
    g.spacing = spacing;
    g.validate(source);
    return g;
}

}  // namespace

Grid2<double> npyToGrid(const NpyArray& a, const Point2& origin, double spacing, const std::string& source) {
    if (a.shape.size() != 2) fail(source, "expected an H x W array, got shape " + shapeText(a.shape));
    return Grid2<double>(geometryOf(a, origin, spacing, source), a.values);
}

MetricField npyToMetric(const NpyArray& a, const Point2& origin, double spacing, ScalarKind kind,
                        const std::string& source) {
    if (a.shape.size() == 2) return MetricField::isotropic(npyToGrid(a, origin, spacing, source), kind, source);
    if (a.shape.size() != 3 || a.shape[2] != 3)
        fail(source,
             "expected an H x W scalar field or an H x W x 3 metric (m11, m12, m22), got shape " + shapeText(a.shape));
    const GridGeometry g = geometryOf(a, origin, spacing, source);
    Grid2<Tensor2> t(g);
    for (std::size_t i = 0; i < t.size(); ++i)
        t[i] = Tensor2(a.values[3 * i], a.values[3 * i + 1], a.values[3 * i + 2]);
    MetricField m(std::move(t));
    m.validate(source);
    return m;
}

MetricField readMetricNpy(const std::string& path, const Point2& origin, double spacing, ScalarKind kind) {
    return npyToMetric(readNpy(path), origin, spacing, kind, path);
}

namespace {

void writeHeader(std::ostream& out, const char* descr, const std::vector<std::size_t>& shape) {
    std::string dict =
        std::string("{'descr': '") + descr + "', 'fortran_order': False, 'shape': " + shapeText(shape) + ", }";
    const std::size_t total = 10 + dict.size() + 1;
    dict.append((64 - total % 64) % 64, ' ');
    dict += '\n';
    const std::size_t len = dict.size();
    const char pre[10] = {'\x93', 'N', 'U', 'M', 'P', 'Y', 1, 0, char(len & 0xff), char(len >> 8)};
    out.write(pre, 10);
    out.write(dict.data(), std::streamsize(dict.size()));
}

template <class T>
void writeGrid(std::ostream& out, const Grid2<T>& g, const char* descr) {
    writeHeader(out, descr, {std::size_t(g.height()), std::size_t(g.width())});
    out.write(reinterpret_cast<const char*>(g.data().data()), std::streamsize(g.data().size() * sizeof(T)));
}

}  // namespace

void writeNpy(std::ostream& out, const Grid2<double>& g) { writeGrid(out, g, "<f8"); }
void writeNpy(std::ostream& out, const Grid2<float>& g) { writeGrid(out, g, "<f4"); }
void writeNpy(std::ostream& out, const Grid2<std::int32_t>& g) { writeGrid(out, g, "<i4"); }
void writeNpy(std::ostream& out, const Grid2<std::uint8_t>& g) { writeGrid(out, g, "|u1"); }

void writeMetricNpy(std::ostream& out, const MetricField& m) {
    const GridGeometry& g = m.geometry();
    writeHeader(out, "<f8", {std::size_t(g.height), std::size_t(g.width), 3});
    std::vector<double> v;
    v.reserve(g.size() * 3);
    for (std::size_t i = 0; i < g.size(); ++i) v.insert(v.end(), {m.node(i).m11, m.node(i).m12, m.node(i).m22});
    out.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * sizeof(double)));
}

template <class T>
static void writeNpyFile(const std::string& path, const Grid2<T>& g) {
    writeFileAtomically(
        path, [&](std::ostream& out) { writeNpy(out, g); }, true);
}

void writeNpy(const std::string& path, const Grid2<double>& g) { writeNpyFile(path, g); }
void writeNpy(const std::string& path, const Grid2<float>& g) { writeNpyFile(path, g); }
void writeNpy(const std::string& path, const Grid2<std::int32_t>& g) { writeNpyFile(path, g); }
void writeNpy(const std::string& path, const Grid2<std::uint8_t>& g) { writeNpyFile(path, g); }
void writeMetricNpy(const std::string& path, const MetricField& m) {
    writeFileAtomically(
        path, [&](std::ostream& out) { writeMetricNpy(out, m); }, true);
}

}  // namespace riemesh::core
