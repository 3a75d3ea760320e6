#pragma once
// Writing a rendered frame: one multi-channel OpenEXR file (through OpenEXR), with
// per-channel half/float storage, lossless compression and typed metadata,
// written to a temporary name in the destination folder and renamed into
// place so a crash never leaves a truncated file that looks valid.

#include <array>
#include <string>
#include <variant>
#include <vector>

namespace smear::image {

struct ExrChannel {
    std::string name;           // e.g. "R", "N.X", "R.variance"
    std::vector<float> values;  // width * height, rows top to bottom
    bool half = false;          // stored as 16-bit half instead of 32-bit float
};

// A 4x4 matrix in Imath's row-vector convention (p' = p * M, row-major
// storage), as EXR's standard worldToCamera / worldToNDC attributes expect.
using ExrMatrix = std::array<float, 16>;

struct ExrAttribute {
    std::string name;
    std::variant<int, float, double, std::string, ExrMatrix> value;
};

struct ExrFrame {
    int width = 0;
    int height = 0;
    std::vector<ExrChannel> channels;
    std::vector<ExrAttribute> attributes;
    std::string compression = "zip";  // lossless: "zip", "piz", "zips", "none"
};

// Creates missing parent folders. Throws std::runtime_error naming the path on
// any failure (bad channel sizes, unwritable folder, OpenEXR errors); the
// temporary file is removed on failure.
void WriteExrAtomic(const std::string& path, const ExrFrame& frame);

// FNV-1a, 64-bit: a stable content hash for the smear/hash attribute.
class Fnv1a64 {
public:
    void Add(const void* data, std::size_t size);
    void Add(const std::string& text) { Add(text.data(), text.size()); }
    template <typename T>
    void AddValue(const T& value) {
        Add(&value, sizeof(T));
    }
    // Adds a file's bytes, or just its name when it cannot be read.
    void AddFile(const std::string& path);
    unsigned long long value() const { return hash_; }
    std::string Hex() const;

private:
    unsigned long long hash_ = 0xcbf29ce484222325ull;
};

}  // namespace smear::image
