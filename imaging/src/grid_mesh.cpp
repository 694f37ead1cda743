#include "riemesh/imaging/grid_mesh.hpp"

#include "riemesh/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace riemesh::imaging {

core::TriMesh rectangleGridMesh(int width, int height, int cols, int rows) {
    if (width < 2 || height < 2 || cols < 2 || rows < 2)
        throw core::InputError("rectangleGridMesh: need an image of at least 2 x 2 pixels and 2 x 2 vertices, got " +
                               std::to_string(width) + " x " + std::to_string(height) + " pixels and " +
                               std::to_string(cols) + " x " + std::to_string(rows) + " vertices");
    core::TriMesh m;
    for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c)
            m.vertices.emplace_back(double(width - 1) * c / (cols - 1), double(height - 1) * r / (rows - 1));
    auto id = [cols](int r, int c) { return r * cols + c; };
    for (int r = 0; r + 1 < rows; ++r)
        for (int c = 0; c + 1 < cols; ++c) {
            const int a = id(r, c), b = id(r, c + 1), d = id(r + 1, c), e = id(r + 1, c + 1);
            // y grows downwards in images, but orientation is computed in (x, y): a=(0,0) b=(1,0) e=(1,1) is CCW.
            if ((r + c) % 2 == 0) {
                m.triangles.push_back({a, b, e});
                m.triangles.push_back({a, e, d});
            } else {
                m.triangles.push_back({a, b, d});
                m.triangles.push_back({b, e, d});
            }
        }
    return m;
}

core::TriMesh rectangleGridMeshWithBudget(int width, int height, int vertices) {
    const double aspect = double(std::max(width - 1, 1)) / double(std::max(height - 1, 1));
    const double rows = std::sqrt(std::max(vertices, 4) / aspect);
    const int r = std::max(2, int(std::lround(rows)));
    const int c = std::max(2, int(std::lround(double(vertices) / r)));
    return rectangleGridMesh(width, height, std::min(c, width), std::min(r, height));
}

}  // namespace riemesh::imaging
