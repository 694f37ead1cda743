#include "riemesh/imaging/approximation.hpp"

#include "riemesh/core/enum_names.hpp"
#include "riemesh/core/error.hpp"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <string>

namespace riemesh::imaging {

namespace {
constexpr core::EnumName<FitMethod> kFitNames[] = {{FitMethod::LeastSquares, "l2"},
                                                   {FitMethod::Interpolate, "interpolate"}};
}  // namespace

const char* toString(FitMethod method) { return core::nameOf(method, kFitNames); }

FitMethod parseFitMethod(std::string_view name) { return core::parseName(name, kFitNames, "fit"); }

double sampleBilinear(const ImageValues& image, double x, double y, int channel) {
    x = std::clamp(x, 0.0, double(image.width - 1));
    y = std::clamp(y, 0.0, double(image.height - 1));
    const int c0 = std::min(int(x), image.width - 1), r0 = std::min(int(y), image.height - 1);
    const int c1 = std::min(c0 + 1, image.width - 1), r1 = std::min(r0 + 1, image.height - 1);
    const double fx = x - c0, fy = y - r0;
    const double top = (1 - fx) * image.at(r0, c0, channel) + fx * image.at(r0, c1, channel);
    const double bottom = (1 - fx) * image.at(r1, c0, channel) + fx * image.at(r1, c1, channel);
    return (1 - fy) * top + fy * bottom;
}

namespace {

void checkInputs(const core::TriMesh& mesh, const PixelMap& map, const ImageValues& image) {
    if (map.width != image.width || map.height != image.height)
        throw core::InputError("fitVertexValues: pixel map is " + std::to_string(map.width) + " x " +
                               std::to_string(map.height) + ", image is " + std::to_string(image.width) + " x " +
                               std::to_string(image.height));
    if (map.start.size() != mesh.triangles.size() + 1)
        throw core::InputError("fitVertexValues: pixel map was made for another mesh");
    if (image.channels < 1) throw core::InputError("fitVertexValues: image has no channels");
}

std::vector<double> interpolatedValues(const core::TriMesh& mesh, const ImageValues& image) {
    const int ch = image.channels;
    std::vector<double> v(mesh.vertices.size() * std::size_t(ch));
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
        for (int k = 0; k < ch; ++k)
            v[i * std::size_t(ch) + std::size_t(k)] =
                sampleBilinear(image, mesh.vertices[i].x(), mesh.vertices[i].y(), k);
    return v;
}

/// Least squares: per-triangle 3x3 blocks, then one sparse LDLT shared by all channels.
std::vector<double> leastSquaresValues(const core::TriMesh& mesh, const PixelMap& map, const ImageValues& image,
                                       const std::vector<double>& interp, double regularisation) {
    const int ch = image.channels;
    const Eigen::Index n = Eigen::Index(mesh.vertices.size());
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(mesh.triangles.size() * 9 + std::size_t(n));
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n, ch);
    Eigen::VectorXd diag = Eigen::VectorXd::Zero(n);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        double m[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
        const auto& tri = mesh.triangles[t];
        for (std::uint32_t q = map.start[t]; q < map.start[t + 1]; ++q) {
            const std::uint32_t p = map.pixels[q];
            const auto& w = map.weights[p];
            const float* px = &image.data[std::size_t(p) * std::size_t(ch)];
            for (int a = 0; a < 3; ++a) {
                for (int b = 0; b < 3; ++b) m[a][b] += double(w[a]) * double(w[b]);
                for (int k = 0; k < ch; ++k) rhs(tri[a], k) += double(w[a]) * double(px[k]);
            }
        }
        if (map.pixelsOf(t) == 0) continue;
        for (int a = 0; a < 3; ++a) {
            diag[tri[a]] += m[a][a];
            for (int b = 0; b < 3; ++b) trip.emplace_back(tri[a], tri[b], m[a][b]);
        }
    }
    const double meanDiag = n > 0 ? std::max(diag.sum() / double(n), 1e-12) : 1.0;
    const double lambda = std::max(regularisation, 1e-12) * meanDiag;
    for (Eigen::Index i = 0; i < n; ++i) {
        trip.emplace_back(i, i, lambda);
        for (int k = 0; k < ch; ++k) rhs(i, k) += lambda * interp[std::size_t(i) * std::size_t(ch) + std::size_t(k)];
    }
    Eigen::SparseMatrix<double> A(n, n);
    A.setFromTriplets(trip.begin(), trip.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
    if (solver.info() != Eigen::Success) throw core::InputError("fitVertexValues: normal equations are singular");
    const Eigen::MatrixXd x = solver.solve(rhs);
    std::vector<double> v(std::size_t(n) * std::size_t(ch));
    for (Eigen::Index i = 0; i < n; ++i)
        for (int k = 0; k < ch; ++k) v[std::size_t(i) * std::size_t(ch) + std::size_t(k)] = x(i, k);
    return v;
}

}  // namespace

double plMeanSquaredError(const core::TriMesh& mesh, const PixelMap& map, const ImageValues& image,
                          const std::vector<double>& values) {
    const std::size_t ch = std::size_t(image.channels);
    double sum = 0;
    std::size_t count = 0;
    forEachPlValue(mesh, map, values, ch, [&](std::size_t p, const double* f) {
        for (std::size_t k = 0; k < ch; ++k) {
            const double e = f[k] - image.data[p * ch + k];
            sum += e * e;
        }
        ++count;
    });
    return count ? sum / double(count * ch) : 0.0;
}

FitResult fitVertexValues(const core::TriMesh& mesh, const PixelMap& map, const ImageValues& image,
                          const FitOptions& options) {
    checkInputs(mesh, map, image);
    FitResult r;
    r.channels = image.channels;
    r.values = interpolatedValues(mesh, image);
    if (options.method == FitMethod::LeastSquares)
        r.values = leastSquaresValues(mesh, map, image, r.values, options.regularisation);
    r.pixels = map.pixelCount() - map.uncovered;
    r.mse = plMeanSquaredError(mesh, map, image, r.values);
    return r;
}

void storeVertexValues(core::TriMesh& mesh, const FitResult& fit) {
    mesh.attributeCount = fit.channels;
    mesh.attributes = fit.values;
}

}  // namespace riemesh::imaging
