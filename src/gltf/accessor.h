#pragma once
// Bounds-checked glTF accessor reading. Everything a file says about where its
// data lives (buffer views, offsets, strides, counts, sparse substitutions) is
// checked against the bytes actually loaded before a byte is read, so a
// hostile or truncated file gets an ImportError, never a read out of bounds.

#include <tiny_gltf.h>

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace smear::gltf {

// A file that cannot be imported. The importer turns it into a DiagnosticError
// at the file's path; the message names the accessor, node or animation.
class ImportError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// glTF 2.0 §3.11: a normalised integer component as a real number.
// signed byte max(c / 127, -1), unsigned byte c / 255,
// signed short max(c / 32767, -1), unsigned short c / 65535.
double DecodeNormalized(int component_type, int64_t c);

// The elements of an accessor, decoded to doubles: `components` numbers per
// element (1 for SCALAR .. 4 for VEC4), normalised integers decoded as §3.11
// says, plain integers converted exactly, sparse substitutions applied.
struct AccessorValues {
    int type = 0;            // TINYGLTF_TYPE_*
    int component_type = 0;  // TINYGLTF_COMPONENT_TYPE_*
    bool normalized = false;
    int components = 0;
    size_t count = 0;
    std::vector<double> values;  // count * components
    double at(size_t element, int component) const {
        return values[element * static_cast<size_t>(components) + static_cast<size_t>(component)];
    }
};

// What a reader accepts; anything else is an ImportError naming `what`
// ("accessor 4 (POSITION of mesh \"Cube\" primitive 0)").
struct AccessorRule {
    std::span<const int> types;             // TINYGLTF_TYPE_* allowed
    std::span<const int> component_types;   // plain (not normalised) component types allowed
    std::span<const int> normalized_types;  // normalised component types allowed
};

// Throws ImportError for an index out of range, an accessor the rule does not
// allow, or any byte range outside the data loaded.
AccessorValues ReadAccessor(const tinygltf::Model& model, int index, const AccessorRule& rule,
                            const std::string& what);

// "accessor 4 (what)": how every message names an accessor.
std::string AccessorName(int index, const std::string& what);

}  // namespace smear::gltf
