#include "riemesh/fastmarch/fast_marching.hpp"

#include "riemesh/core/error.hpp"
#include "riemesh/fastmarch/hopf_lax.hpp"

#include "grid_cells.hpp"
#include "radix_queue.hpp"

#include <boost/heap/d_ary_heap.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <type_traits>
#include <stdexcept>
#include <string>

namespace riemesh::fastmarch {

using core::GridGeometry;
using core::InputError;
using core::Point2;
using core::Tensor2;

namespace {

// Node states. Accepted nodes carry the epoch of the propagation that accepted them, so
// starting a propagation "settles" every accepted node in O(1) (no grid clearing): a node is
// final for the current propagation iff state == epoch, and usable as an upwind value iff
// state >= kSettled.
constexpr std::uint8_t kFar = 0, kWall = 1, kTrial = 2, kSettled = 3, kFirstEpoch = 4;
constexpr double kInf = std::numeric_limits<double>::infinity();

using Entry = detail::QueueEntry;
// Boost heaps are max-heaps for their comparator: "a below b" when a is later (larger value).
struct Later {
    bool operator()(const Entry& a, const Entry& b) const { return a.value > b.value; }
};
using LazyHeap = boost::heap::d_ary_heap<Entry, boost::heap::arity<4>, boost::heap::compare<Later>>;
using MutableHeap =
    boost::heap::d_ary_heap<Entry, boost::heap::arity<4>, boost::heap::compare<Later>, boost::heap::mutable_<true>>;

// Lazy insertion: a lowered node is pushed again; entries that no longer match are skipped.
struct LazyQueue {
    LazyHeap heap;
    void push(double v, std::uint32_t x, bool /*inHeap*/) { heap.push(Entry{v, x}); }
    std::size_t bytes() const { return heap.size() * sizeof(Entry); }
};

// Mutable heap: one handle per node, decrease-key in place.
struct MutableQueue {
    MutableHeap heap;
    std::vector<MutableHeap::handle_type> handles;
    void push(double v, std::uint32_t x, bool inHeap) {
        if (inHeap)
            heap.increase(handles[x], Entry{v, x});  // priority rises as the value falls
        else
            handles[x] = heap.push(Entry{v, x});
    }
    std::size_t bytes() const {
        return handles.capacity() * sizeof(MutableHeap::handle_type) +
               heap.size() * (sizeof(Entry) + 4 * sizeof(void*));
    }
};

// Radix heap (monotone): lazy insertion as LazyQueue.
struct RadixQueue {
    detail::RadixHeap heap;
    void push(double v, std::uint32_t x, bool /*inHeap*/) { heap.push(Entry{v, x}); }
    std::size_t bytes() const { return heap.bytes(); }
};

std::string pointText(const Point2& p) {
    std::ostringstream os;
    os << "(" << p.x() << ", " << p.y() << ")";
    return os.str();
}

}  // namespace

struct FastMarcher::Impl {
    const core::MetricField* metric = nullptr;
    FastMarchOptions opt;
    StencilField st;
    core::Grid2<double> U;
    core::Grid2<std::int32_t> L;
    std::vector<std::uint8_t> S;
    LazyQueue lazy;
    MutableQueue mut;
    RadixQueue radix;
    std::vector<Source> sources;
    std::vector<std::uint32_t> targetNodes;  // corners of the target cells (inside the mask)
    std::vector<std::uint32_t> pending;      // target nodes not final yet in this propagation
    std::uint8_t epoch = kFirstEpoch;
    double spacing2 = 1;   // grid spacing squared
    bool uniform = false;  // every node holds the same tensor
    std::size_t accepted = 0, acceptedRun = 0, touchedRun = 0;

    bool heapEmpty() const {
        return opt.heap == HeapKind::Lazy ? lazy.heap.empty()
                                          : (opt.heap == HeapKind::Radix ? radix.heap.empty() : mut.heap.empty());
    }
    const Entry& heapTop() const {
        return opt.heap == HeapKind::Lazy ? lazy.heap.top()
                                          : (opt.heap == HeapKind::Radix ? radix.heap.top() : mut.heap.top());
    }
    // Calls f(queue, std::bool_constant<uniform>) with the queue and metric kind of the options.
    template <class F>
    decltype(auto) dispatch(F&& f) {
        auto withQueue = [&](auto& q) -> decltype(auto) {
            return uniform ? f(q, std::true_type{}) : f(q, std::false_type{});
        };
        if (opt.heap == HeapKind::Lazy) return withQueue(lazy);
        if (opt.heap == HeapKind::Radix) return withQueue(radix);
        return withQueue(mut);
    }

    StopReason reason(bool* isDone) const {
        *isDone = true;
        if (heapEmpty()) return StopReason::Exhausted;
        if (acceptedRun >= opt.maxAccepted) return StopReason::NodeCount;
        if (heapTop().value > opt.maxDistance) return StopReason::DistanceBound;
        if (!targetNodes.empty() && pending.empty()) return StopReason::TargetsReached;
        *isDone = false;
        return StopReason::Exhausted;
    }
    bool done() const {
        bool d = false;
        reason(&d);
        return d;
    }

    void reset() {
        const GridGeometry& g = st.geometry();
        if (U.size() != g.size())
            U = core::Grid2<double>(g, kInf);
        else
            std::fill(U.data().begin(), U.data().end(), kInf);
        if (L.size() != g.size())
            L = core::Grid2<std::int32_t>(g, -1);
        else
            std::fill(L.data().begin(), L.data().end(), -1);
        S.resize(g.size());
        for (std::size_t i = 0; i < S.size(); ++i) S[i] = st.inside(i) ? kFar : kWall;
        lazy.heap.clear();
        mut.heap.clear();
        sources.clear();
        epoch = kFirstEpoch;
        accepted = acceptedRun = touchedRun = 0;
        pending.clear();
    }

    // Settles the accepted nodes of the current epoch (they may decrease again) in O(1),
    // with an O(grid) relabelling once every 252 epochs.
    void nextEpoch() {
        if (epoch == 255) {
            for (std::uint8_t& s : S)
                if (s >= kFirstEpoch) s = kSettled;
            epoch = kFirstEpoch;
        } else {
            ++epoch;
        }
    }

    void startPropagation() {
        acceptedRun = touchedRun = 0;
        pending.clear();
        for (std::uint32_t t : targetNodes)
            if (S[t] != kWall) pending.push_back(t);
    }

    // Lowers x to v (label l) if that is an improvement and x is not final.
    template <class Q>
    void lower(Q& q, std::uint32_t x, double v, std::int32_t l) {
        const std::uint8_t sx = S[x];
        if (sx == kWall || sx == epoch || !(v < U[x])) return;
        if (sx != kTrial) ++touchedRun;
        U[x] = v;
        L[x] = l;
        q.push(v, x, sx == kTrial);
        S[x] = kTrial;
    }

    // Offset (grid steps) from x to its 8-neighbour y.
    Point2 neighbourOffset(std::uint32_t x, std::uint32_t y) const {
        const GridGeometry& g = U.geometry();
        const int dr = g.rowOf(y) - g.rowOf(x), dc = g.colOf(y) - g.colOf(x);
        return Point2(dc, dr);
    }

    template <bool Uniform, class Q>
    void relaxFrom(Q& q, std::uint32_t y);
    template <bool Uniform, class Q>
    void stepT(Q& q);
    template <bool Uniform, class Q>
    void runT(Q& q) {
        while (!done()) stepT<Uniform>(q);
    }
    // Accepts one node (heap and metric kinds dispatched once per call).
    void stepAny() {
        dispatch([&](auto& q, auto u) { stepT<decltype(u)::value>(q); });
    }
    void runAny() {
        dispatch([&](auto& q, auto u) { runT<decltype(u)::value>(q); });
    }
    template <class Q>
    void seed(Q& q, const Source& s, int label);
    template <bool Uniform, class Q>
    std::size_t reopenT(Q& q, const std::vector<std::uint32_t>& nodes);
    std::size_t reopenAny(const std::vector<std::uint32_t>& nodes) {
        return dispatch([&](auto& q, auto u) { return reopenT<decltype(u)::value>(q, nodes); });
    }

    template <class Q>
    void dropStale(Q& q) {
        while (!q.heap.empty()) {
            const Entry& e = q.heap.top();
            if (S[e.node] == kTrial && U[e.node] == e.value) break;
            q.heap.pop();
        }
    }

    void updatePending(std::uint32_t y) {
        if (pending.empty()) return;
        const double front = heapEmpty() ? kInf : heapTop().value;
        std::erase_if(pending,
                      [&](std::uint32_t t) { return t == y || S[t] == epoch || (S[t] >= kSettled && U[t] <= front); });
    }
};

// The inner loop: node y was just accepted; update every x whose stencil contains y, from
// the one-sided value and the two stencil triangles of x that have y as a vertex.
// Uniform: the metric is the same tensor everywhere (read once instead of per node).
template <bool Uniform, class Q>
void FastMarcher::Impl::relaxFrom(Q& q, std::uint32_t y) {
    const double uy = U[y];
    const std::int32_t ly = L[y];
    const Tensor2* tensors = metric->tensors().data().data();
    const double h2 = spacing2;  // stencil offsets are in grid steps; lengths are physical
    st.forEachReverse(y, [&](std::size_t xi, int k) {
        const std::uint32_t x = std::uint32_t(xi);
        if (S[x] == epoch) return;  // final; walls have no reverse entries
        const Tensor2& m = Uniform ? tensors[0] : tensors[x];
        if (k == StencilField::kFallbackSlot) {  // truncated stencil: one-sided from a grid neighbour
            lower(q, x, uy + std::sqrt(h2 * m.quad(neighbourOffset(x, y))), ly);
            return;
        }
        const StencilShape& sh = st.shape(x);
        const double ux = sh.dx[k], uyc = sh.dy[k];
        const double mu0 = m.m11 * ux + m.m12 * uyc, mu1 = m.m12 * ux + m.m22 * uyc;  // M u
        const double guu = h2 * (ux * mu0 + uyc * mu1);
        double best = uy + std::sqrt(guu);
        std::int32_t bestLabel = ly;
        const std::uint8_t valid = st.validMask(x);
        const int n = sh.count;
        const int sides[2] = {k == 0 ? n - 1 : k - 1, k == n - 1 ? 0 : k + 1};
        for (int side : sides) {
            if (!(valid >> side & 1)) continue;
            const std::uint32_t z = std::uint32_t(std::int64_t(x) + sh.linear[side]);
            if (S[z] < kSettled) continue;
            const double vx = sh.dx[side], vy = sh.dy[side];
            const double guv = h2 * (vx * mu0 + vy * mu1);
            const double gvv = h2 * (vx * (m.m11 * vx + m.m12 * vy) + vy * (m.m12 * vx + m.m22 * vy));
            const TriangleUpdate t = solveTriangle(guu, guv, gvv, uy, U[z]);
            if (t.valid && t.value < best) {
                best = t.value;
                bestLabel = t.weightU >= t.weightV ? ly : L[z];
            }
        }
        lower(q, x, best, bestLabel);
    });
}

template <bool Uniform, class Q>
void FastMarcher::Impl::stepT(Q& q) {
    const std::uint32_t y = q.heap.top().node;
    q.heap.pop();
    S[y] = epoch;
    ++accepted;
    ++acceptedRun;
    relaxFrom<Uniform>(q, y);
    if constexpr (!std::is_same_v<Q, MutableQueue>) dropStale(q);
    updatePending(y);
}

// Forgets the nodes, then relaxes from every settled node of their stencils and grid
// neighbours (each once): those values stay and seed the front into the region.
template <bool Uniform, class Q>
std::size_t FastMarcher::Impl::reopenT(Q& q, const std::vector<std::uint32_t>& nodes) {
    const GridGeometry& g = U.geometry();
    nextEpoch();
    startPropagation();
    for (std::uint32_t x : nodes) {
        if (x >= S.size()) throw InputError("reopen: node " + std::to_string(x) + " is off the grid");
        if (S[x] == kWall) continue;
        U[x] = kInf;
        L[x] = -1;
        S[x] = kFar;
    }
    std::vector<std::uint32_t> border;
    auto consider = [&](std::int64_t y) {
        if (y < 0 || std::size_t(y) >= S.size() || S[std::size_t(y)] < kSettled) return;
        border.push_back(std::uint32_t(y));
    };
    for (std::uint32_t x : nodes) {
        if (S[x] != kFar) continue;
        const StencilShape& sh = st.shape(x);
        const std::uint8_t valid = st.validMask(x);
        for (int k = 0; k < sh.count; ++k)
            if (valid >> k & 1) consider(std::int64_t(x) + sh.linear[k]);
        const int r = g.rowOf(x), c = g.colOf(x);
        for (int dr = -1; dr <= 1; ++dr)
            for (int dc = -1; dc <= 1; ++dc)
                if ((dr || dc) && r + dr >= 0 && r + dr < g.height && c + dc >= 0 && c + dc < g.width)
                    consider(std::int64_t(x) + std::int64_t(dr) * g.width + dc);
    }
    std::sort(border.begin(), border.end());
    border.erase(std::unique(border.begin(), border.end()), border.end());
    for (std::uint32_t y : border) relaxFrom<Uniform>(q, y);
    return border.size();
}

template <class Q>
void FastMarcher::Impl::seed(Q& q, const Source& s, int label) {
    const GridGeometry& g = U.geometry();
    const Tensor2 ms = metric->at(s.position);
    auto give = [&](std::size_t x) {
        lower(q, std::uint32_t(x), s.startValue + ms.norm(g.position(x) - s.position), label);
    };
    const CellCorners cc = cellCorners(g, s.position);
    for (int i = 0; i < cc.count; ++i) give(cc.node[i]);
    if (!opt.exactStencilNeighbours) return;
    const std::size_t nearest = nearestNode(g, s.position);
    const StencilShape& sh = st.shape(nearest);
    for (int k = 0; k < sh.count; ++k)
        if (st.validMask(nearest) >> k & 1) give(std::size_t(std::int64_t(nearest) + sh.linear[k]));
}

FastMarcher::FastMarcher(const core::MetricField& metric, FastMarchOptions options,
                         const core::Grid2<std::uint8_t>* mask)
    : impl_(std::make_unique<Impl>()) {
    Impl& d = *impl_;
    metric.validate("metric");
    d.metric = &metric;
    d.opt = std::move(options);
    d.st = StencilField::build(metric, d.opt.stencil, mask);
    d.spacing2 = metric.geometry().spacing * metric.geometry().spacing;
    const auto& t = metric.tensors().data();
    d.uniform = std::all_of(t.begin(), t.end(), [&](const Tensor2& m) { return m == t.front(); });
    const GridGeometry& g = metric.geometry();
    if (d.opt.heap == HeapKind::Mutable) d.mut.handles.resize(g.size());
    for (const Point2& t : d.opt.targets) {
        if (!t.allFinite() || !g.contains(t)) throw InputError("target point " + pointText(t) + " is outside the grid");
        const CellCorners cc = cellCorners(g, t);
        for (int i = 0; i < cc.count; ++i)
            if (d.st.inside(cc.node[i])) d.targetNodes.push_back(std::uint32_t(cc.node[i]));
    }
    d.reset();
}

FastMarcher::~FastMarcher() = default;
FastMarcher::FastMarcher(FastMarcher&&) noexcept = default;
FastMarcher& FastMarcher::operator=(FastMarcher&&) noexcept = default;

void FastMarcher::init() { impl_->reset(); }

int FastMarcher::addSource(const Source& source) {
    Impl& d = *impl_;
    const GridGeometry& g = d.U.geometry();
    const Point2& p = source.position;
    // the name for the messages, only when there is one (sampling adds a source per point)
    auto name = [&] { return "source " + std::to_string(d.sources.size()) + " at " + pointText(p); };
    if (!p.allFinite() || !g.contains(p)) {
        std::ostringstream os;
        os << name() << " is outside the grid [" << g.minCorner().x() << ", " << g.maxCorner().x() << "] x ["
           << g.minCorner().y() << ", " << g.maxCorner().y() << "]";
        throw InputError(os.str());
    }
    const std::size_t nearest = nearestNode(g, p);
    if (!d.st.inside(nearest))
        throw InputError(name() + " is outside the domain mask (nearest node row " + std::to_string(g.rowOf(nearest)) +
                         ", col " + std::to_string(g.colOf(nearest)) + ")");
    if (!std::isfinite(source.startValue)) throw InputError(name() + ": start value is not finite");
    const bool fresh = d.done();
    d.nextEpoch();
    if (fresh) d.startPropagation();
    Source s = source;
    if (s.label < 0) s.label = int(d.sources.size());
    d.sources.push_back(s);
    d.dispatch([&](auto& q, auto) { d.seed(q, s, s.label); });
    return s.label;
}

bool FastMarcher::step() {
    Impl& d = *impl_;
    if (d.done()) return false;
    d.stepAny();
    return true;
}

bool FastMarcher::done() const { return impl_->done(); }

StopReason FastMarcher::run() {
    impl_->runAny();
    return stopReason();
}

std::size_t FastMarcher::insert(const Source& source) {
    addSource(source);
    run();
    return impl_->touchedRun;
}

std::size_t FastMarcher::reopen(const std::vector<std::uint32_t>& nodes) {
    Impl& d = *impl_;
    if (!d.heapEmpty()) throw std::logic_error("FastMarcher::reopen() needs a finished propagation (queue empty)");
    return d.reopenAny(nodes);
}

void FastMarcher::restore(const FastMarchResult& result) {
    Impl& d = *impl_;
    const GridGeometry& g = d.st.geometry();
    if (result.distance.size() != g.size() || result.labels.size() != g.size())
        throw InputError("restore: the result's grid (" + std::to_string(result.distance.size()) +
                         " nodes) differs from the marcher's (" + std::to_string(g.size()) + ")");
    d.reset();
    d.U = result.distance;
    d.L = result.labels;
    d.sources = result.sources;
    for (std::size_t i = 0; i < d.S.size(); ++i)
        if (d.S[i] != kWall && std::isfinite(d.U.data()[i])) d.S[i] = kSettled;
}

StopReason FastMarcher::stopReason() const {
    bool isDone = false;
    return impl_->reason(&isDone);
}

const core::Grid2<double>& FastMarcher::distance() const { return impl_->U; }
const core::Grid2<std::int32_t>& FastMarcher::labels() const { return impl_->L; }
const std::vector<Source>& FastMarcher::sources() const { return impl_->sources; }
const StencilField& FastMarcher::stencils() const { return impl_->st; }
const core::MetricField& FastMarcher::metric() const { return *impl_->metric; }
std::size_t FastMarcher::acceptedCount() const { return impl_->accepted; }
std::size_t FastMarcher::acceptedInPropagation() const { return impl_->acceptedRun; }
std::size_t FastMarcher::touchedInPropagation() const { return impl_->touchedRun; }

std::size_t FastMarcher::memoryBytes() const {
    const Impl& d = *impl_;
    return d.st.memoryBytes() + d.U.size() * sizeof(double) + d.L.size() * sizeof(std::int32_t) + d.S.capacity() +
           d.lazy.bytes() + d.mut.bytes() + d.radix.bytes();
}

FastMarchResult FastMarcher::result() const {
    const Impl& d = *impl_;
    return FastMarchResult{d.U, d.L, d.sources, d.accepted, d.touchedRun, stopReason(), d.opt.stencil};
}

FastMarchResult FastMarcher::takeResult() {
    Impl& d = *impl_;
    const StopReason why = stopReason();
    return FastMarchResult{std::move(d.U), std::move(d.L), d.sources, d.accepted, d.touchedRun, why, d.opt.stencil};
}

FastMarchResult fastMarch(const core::MetricField& metric, const std::vector<Source>& sources,
                          const FastMarchOptions& options, const core::Grid2<std::uint8_t>* mask) {
    FastMarcher fm(metric, options, mask);
    for (const Source& s : sources) fm.addSource(s);
    fm.run();
    return fm.takeResult();
}

}  // namespace riemesh::fastmarch
