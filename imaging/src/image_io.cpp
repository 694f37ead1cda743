#include "riemesh/imaging/image_io.hpp"

#include "riemesh/core/atomic_file.hpp"
#include "riemesh/core/error.hpp"

#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

namespace riemesh::imaging {

cv::Mat readImage(const std::string& path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) throw core::InputError(path + ": no such file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw core::InputError(path + ": cannot open for reading");
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (bytes.empty()) throw core::InputError(path + ": the file is empty");
    cv::Mat image;
    try {
        image = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception& e) {
        throw core::InputError(path + ": cannot decode the image (" + e.msg + ")");
    }
    if (image.empty()) throw core::InputError(path + ": not an image format this build can decode");
    return image;
}

void writeImage(const std::string& path, const cv::Mat& image) {
    const std::string ext = std::filesystem::path(path).extension().string();
    if (ext.empty()) throw core::InputError(path + ": picture file name needs an extension such as .png");
    std::vector<uchar> buf;
    try {
        if (!cv::imencode(ext, image, buf)) throw core::InputError(path + ": cannot encode a picture as " + ext);
    } catch (const cv::Exception& e) {
        throw core::InputError(path + ": cannot encode a picture as " + ext + " (" + e.msg + ")");
    }
    core::writeFileAtomically(path, [&buf](std::ostream& out) {
        out.write(reinterpret_cast<const char*>(buf.data()), std::streamsize(buf.size()));
    }, /*binary=*/true);
}

}  // namespace riemesh::imaging
