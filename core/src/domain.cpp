#include "riemesh/core/domain.hpp"

#include "riemesh/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace riemesh::core {

namespace {

std::string pointText(const Point2& p) {
    std::ostringstream s;
    s.precision(10);
    s << "(" << p.x() << ", " << p.y() << ")";
    return s.str();
}

double signedArea(const std::vector<Point2>& v, const std::vector<int>& loop) {
    double a = 0;
    for (std::size_t k = 0; k < loop.size(); ++k) {
        const Point2& p = v[std::size_t(loop[k])];
        const Point2& q = v[std::size_t(loop[(k + 1) % loop.size()])];
        a += p.x() * q.y() - p.y() * q.x();
    }
    return 0.5 * a;
}

/// x where the segment ab crosses the horizontal line y, with the half-open rule
/// (exactly one of a, b strictly below... i.e. (a.y <= y) != (b.y <= y)).
inline bool crossesAt(const Point2& a, const Point2& b, double y, double& x) {
    if ((a.y() <= y) == (b.y() <= y)) return false;
    x = a.x() + (y - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
    return true;
}

}  // namespace

Domain::Domain(PolyData data) : d_(std::move(data)) {
    detail::validatePolyTopology(d_);
    detail::validatePolyCrossings(d_);
    box_.min = box_.max = d_.vertices.front();
    for (const Point2& p : d_.vertices) {
        box_.min = box_.min.cwiseMin(p);
        box_.max = box_.max.cwiseMax(p);
    }
    buildBands();
    buildLoops();
    std::vector<char> state(loops_.size(), 0);
    std::vector<int> touched;
    for (std::size_t h = 0; h < d_.holes.size(); ++h) {
        const int depth = depthAt(d_.holes[h], -1, state, touched);
        if (depth == 0)
            throw InputError(detail::polyWhere(d_.lines, 'h', h) + ": hole " + std::to_string(long(h) + d_.firstIndex) +
                             " at " + pointText(d_.holes[h]) + " is outside the domain");
        if (depth % 2 == 1)
            throw InputError(detail::polyWhere(d_.lines, 'h', h) + ": hole " + std::to_string(long(h) + d_.firstIndex) +
                             " at " + pointText(d_.holes[h]) + " is inside the domain, not in a hole");
    }
    for (std::size_t r = 0; r < d_.regions.size(); ++r)
        if (!contains(d_.regions[r].point))
            throw InputError(detail::polyWhere(d_.lines, 'r', r) + ": region " +
                             std::to_string(long(r) + d_.firstIndex) + " at " + pointText(d_.regions[r].point) +
                             " is not inside the domain");
}

void Domain::buildBands() {
    const std::size_t n = d_.segments.size();
    const double h = box_.max.y() - box_.min.y();
    // Choose the band count so that the total list size stays O(n): a segment spanning dy
    // lands in about dy / h * bands + 1 bands.
    double sumDy = 0;
    for (const auto& g : d_.segments)
        sumDy += std::abs(d_.vertices[std::size_t(g.a)].y() - d_.vertices[std::size_t(g.b)].y());
    const double crossingsPerLine = h > 0 ? sumDy / h : 0;
    std::size_t bands = std::size_t(std::clamp(4.0 * double(n) / (crossingsPerLine + 1.0), 1.0, double(n)));
    bands = std::min<std::size_t>(bands, 1 << 20);
    bandY0_ = box_.min.y();
    bandH_ = h > 0 ? h / double(bands) : 1.0;
    auto bandOf = [&](double y) {
        const double b = std::floor((y - bandY0_) / bandH_);
        return std::size_t(std::clamp(b, 0.0, double(bands - 1)));
    };
    std::vector<std::uint32_t> count(bands + 1, 0);
    for (const auto& g : d_.segments) {
        const double y0 = d_.vertices[std::size_t(g.a)].y(), y1 = d_.vertices[std::size_t(g.b)].y();
        for (std::size_t b = bandOf(std::min(y0, y1)), e = bandOf(std::max(y0, y1)); b <= e; ++b) ++count[b + 1];
    }
    for (std::size_t b = 0; b < bands; ++b) count[b + 1] += count[b];
    bandStart_ = count;
    bandEdges_.assign(count[bands], 0);
    for (std::size_t s = 0; s < n; ++s) {
        const auto& g = d_.segments[s];
        const double y0 = d_.vertices[std::size_t(g.a)].y(), y1 = d_.vertices[std::size_t(g.b)].y();
        for (std::size_t b = bandOf(std::min(y0, y1)), e = bandOf(std::max(y0, y1)); b <= e; ++b)
            bandEdges_[count[b]++] = std::uint32_t(s);
    }
}

template <class F>
void Domain::forEachCrossing(double y, F&& f) const {
    if (bandStart_.empty() || y < box_.min.y() || y > box_.max.y()) return;
    const std::size_t bands = bandStart_.size() - 1;
    const std::size_t b = std::size_t(std::clamp(std::floor((y - bandY0_) / bandH_), 0.0, double(bands - 1)));
    for (std::uint32_t k = bandStart_[b]; k < bandStart_[b + 1]; ++k) {
        const std::uint32_t s = bandEdges_[k];
        const auto& g = d_.segments[s];
        double x;
        if (crossesAt(d_.vertices[std::size_t(g.a)], d_.vertices[std::size_t(g.b)], y, x)) f(s, x);
    }
}

void Domain::buildLoops() {
    const std::size_t n = d_.vertices.size();
    std::vector<std::array<int, 2>> adj(n, {-1, -1});
    for (std::size_t s = 0; s < d_.segments.size(); ++s)
        for (int v : {d_.segments[s].a, d_.segments[s].b}) adj[std::size_t(v)][adj[std::size_t(v)][0] < 0 ? 0 : 1] = int(s);
    loopOfSegment_.assign(d_.segments.size(), -1);
    for (std::size_t start = 0; start < d_.segments.size(); ++start) {
        if (loopOfSegment_[start] >= 0) continue;
        DomainLoop loop;
        int s = int(start), v = d_.segments[start].a;
        do {
            loopOfSegment_[std::size_t(s)] = int(loops_.size());
            loop.vertices.push_back(v);
            loop.segments.push_back(s);
            const auto& g = d_.segments[std::size_t(s)];
            v = g.a == v ? g.b : g.a;
            const auto& a = adj[std::size_t(v)];
            s = a[0] == s ? a[1] : a[0];
        } while (s != int(start));
        loops_.push_back(std::move(loop));
    }
    area_ = 0;
    std::vector<char> state(loops_.size(), 0);
    std::vector<int> touched;
    for (std::size_t l = 0; l < loops_.size(); ++l) {
        DomainLoop& loop = loops_[l];
        loop.depth = depthAt(d_.vertices[std::size_t(loop.vertices[0])], int(l), state, touched);
        loop.hole = loop.depth % 2 == 1;
        const double a = signedArea(d_.vertices, loop.vertices);
        loop.area = std::abs(a);
        area_ += loop.hole ? -loop.area : loop.area;
        if ((a < 0) != loop.hole) {  // orient with the domain on the left
            std::reverse(loop.vertices.begin() + 1, loop.vertices.end());
            std::reverse(loop.segments.begin(), loop.segments.end());
        }
    }
}

int Domain::depthAt(const Point2& p, int exclude) const {
    std::vector<char> state(loops_.size(), 0);
    std::vector<int> touched;
    return depthAt(p, exclude, state, touched);
}

int Domain::depthAt(const Point2& p, int exclude, std::vector<char>& state, std::vector<int>& touched) const {
    // Per-loop parity of the crossings left of p on the horizontal line through p.
    // state[l]: bit 0 = parity, bit 1 = listed in `touched`; both are left cleared.
    state.resize(loops_.size(), 0);
    touched.clear();
    forEachCrossing(p.y(), [&](std::uint32_t s, double x) {
        const int l = loopOfSegment_[s];
        if (l == exclude || x > p.x()) return;
        char& st = state[std::size_t(l)];
        if (!(st & 2)) touched.push_back(l);
        st = char((st ^ 1) | 2);
    });
    int depth = 0;
    for (int l : touched) {
        depth += state[std::size_t(l)] & 1;
        state[std::size_t(l)] = 0;
    }
    return depth;
}

bool Domain::contains(const Point2& p) const {
    if (loops_.empty() || p.x() < box_.min.x() || p.x() > box_.max.x()) return false;
    bool inside = false;
    forEachCrossing(p.y(), [&](std::uint32_t, double x) {
        if (x <= p.x()) inside = !inside;
    });
    return inside;
}

Grid2<std::uint8_t> Domain::rasterize(const GridGeometry& grid) const {
    grid.validate("rasterize");
    Grid2<std::uint8_t> mask(grid, 0);
    std::vector<double> xs;
    for (int row = 0; row < grid.height; ++row) {
        const double y = grid.origin.y() + row * grid.spacing;
        xs.clear();
        forEachCrossing(y, [&](std::uint32_t, double x) { xs.push_back(x); });
        std::sort(xs.begin(), xs.end());
        for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
            // Nodes with xs[k] <= x < xs[k+1], x = origin.x + col * spacing.
            const double c0 = std::ceil((xs[k] - grid.origin.x()) / grid.spacing);
            const double c1 = std::ceil((xs[k + 1] - grid.origin.x()) / grid.spacing);
            const int j0 = int(std::clamp(c0, 0.0, double(grid.width)));
            const int j1 = int(std::clamp(c1, 0.0, double(grid.width)));
            for (int j = j0; j < j1; ++j) mask(row, j) = 1;
        }
    }
    return mask;
}

std::size_t Domain::holeCount() const {
    return std::size_t(std::count_if(loops_.begin(), loops_.end(), [](const DomainLoop& l) { return l.hole; }));
}

std::pair<int, double> Domain::shortestSegment() const {
    std::pair<int, double> best{-1, 0};
    for (std::size_t s = 0; s < d_.segments.size(); ++s) {
        const double len =
            (d_.vertices[std::size_t(d_.segments[s].a)] - d_.vertices[std::size_t(d_.segments[s].b)]).norm();
        if (best.first < 0 || len < best.second) best = {int(s), len};
    }
    return best;
}

double Domain::interiorAngleDeg(std::size_t l, std::size_t k) const {
    const auto& lv = loops_.at(l).vertices;
    const std::size_t m = lv.size();
    const Point2& v = d_.vertices[std::size_t(lv.at(k))];
    const Point2 next = d_.vertices[std::size_t(lv[(k + 1) % m])] - v;
    const Point2 prev = d_.vertices[std::size_t(lv[(k + m - 1) % m])] - v;
    double a = std::atan2(next.x() * prev.y() - next.y() * prev.x(), next.dot(prev));
    if (a <= 0) a += 2 * std::numbers::pi;
    return a * 180.0 / std::numbers::pi;
}

std::pair<int, double> Domain::smallestAngleDeg() const {
    std::pair<int, double> best{-1, 360};
    for (std::size_t l = 0; l < loops_.size(); ++l)
        for (std::size_t k = 0; k < loops_[l].vertices.size(); ++k) {
            const double a = interiorAngleDeg(l, k);
            if (a < best.second) best = {loops_[l].vertices[k], a};
        }
    return best;
}

}  // namespace riemesh::core
