#include "gltf/accessor.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <limits>

namespace smear::gltf {
namespace {

std::string_view TypeName(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR:
            return "SCALAR";
        case TINYGLTF_TYPE_VEC2:
            return "VEC2";
        case TINYGLTF_TYPE_VEC3:
            return "VEC3";
        case TINYGLTF_TYPE_VEC4:
            return "VEC4";
        case TINYGLTF_TYPE_MAT2:
            return "MAT2";
        case TINYGLTF_TYPE_MAT3:
            return "MAT3";
        case TINYGLTF_TYPE_MAT4:
            return "MAT4";
        default:
            return "?";
    }
}

std::string_view ComponentTypeName(int component_type) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
            return "BYTE";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return "UNSIGNED_BYTE";
        case TINYGLTF_COMPONENT_TYPE_SHORT:
            return "SHORT";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
            return "UNSIGNED_SHORT";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
            return "UNSIGNED_INT";
        case TINYGLTF_COMPONENT_TYPE_FLOAT:
            return "FLOAT";
        default:
            return "?";
    }
}

// The component types glTF 2.0 defines (INT and DOUBLE are not among them).
size_t ComponentSize(int component_type) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
            return 2;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT:
            return 4;
        default:
            return 0;
    }
}

int ComponentCount(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR:
            return 1;
        case TINYGLTF_TYPE_VEC2:
            return 2;
        case TINYGLTF_TYPE_VEC3:
            return 3;
        case TINYGLTF_TYPE_VEC4:
            return 4;
        default:
            return 0;  // matrices: nothing smear reads is a matrix
    }
}

template <typename T>
T Load(const unsigned char* p) {
    T v;
    std::memcpy(&v, p, sizeof v);  // glTF is little-endian, as is every host smear builds on
    return v;
}

double DecodeComponent(const unsigned char* p, int component_type, bool normalized) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            const auto c = Load<int8_t>(p);
            return normalized ? DecodeNormalized(component_type, c) : c;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
            const auto c = Load<uint8_t>(p);
            return normalized ? DecodeNormalized(component_type, c) : c;
        }
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            const auto c = Load<int16_t>(p);
            return normalized ? DecodeNormalized(component_type, c) : c;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            const auto c = Load<uint16_t>(p);
            return normalized ? DecodeNormalized(component_type, c) : c;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
            return Load<uint32_t>(p);
        case TINYGLTF_COMPONENT_TYPE_FLOAT:
            return Load<float>(p);
        default:
            return 0.0;
    }
}

// [offset, offset + length) inside a buffer view, inside its buffer: the
// bytes, or an ImportError saying which range does not fit.
const unsigned char* ViewBytes(const tinygltf::Model& model, int view_index, size_t offset,
                               size_t length, const std::string& who) {
    if (view_index < 0 || static_cast<size_t>(view_index) >= model.bufferViews.size())
        throw ImportError(fmt::format("{}: bufferView {} does not exist (the file has {})", who,
                                      view_index, model.bufferViews.size()));
    const tinygltf::BufferView& view = model.bufferViews[static_cast<size_t>(view_index)];
    if (view.buffer < 0 || static_cast<size_t>(view.buffer) >= model.buffers.size())
        throw ImportError(fmt::format("{}: bufferView {} names buffer {}, which does not exist",
                                      who, view_index, view.buffer));
    const tinygltf::Buffer& buffer = model.buffers[static_cast<size_t>(view.buffer)];
    const size_t size = buffer.data.size();
    if (view.byteOffset > size || view.byteLength > size - view.byteOffset)
        throw ImportError(fmt::format(
            "{}: bufferView {} covers bytes {}..{} of buffer {}, which has only {} bytes", who,
            view_index, view.byteOffset, view.byteOffset + view.byteLength, view.buffer, size));
    if (offset > view.byteLength || length > view.byteLength - offset)
        throw ImportError(fmt::format(
            "{}: needs bytes {}..{} of bufferView {}, which is only {} bytes long (accessor out "
            "of range)",
            who, offset, offset + length, view_index, view.byteLength));
    return buffer.data.data() + view.byteOffset + offset;
}

}  // namespace

double DecodeNormalized(int component_type, int64_t c) {
    const double x = static_cast<double>(c);
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
            return std::max(x / 127.0, -1.0);
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return x / 255.0;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
            return std::max(x / 32767.0, -1.0);
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
            return x / 65535.0;
        default:
            return x;
    }
}

std::string AccessorName(int index, const std::string& what) {
    return fmt::format("accessor {} ({})", index, what);
}

AccessorValues ReadAccessor(const tinygltf::Model& model, int index, const AccessorRule& rule,
                            const std::string& what) {
    const std::string who = AccessorName(index, what);
    if (index < 0 || static_cast<size_t>(index) >= model.accessors.size())
        throw ImportError(fmt::format("{} does not exist (the file has {} accessors)", who,
                                      model.accessors.size()));
    const tinygltf::Accessor& a = model.accessors[static_cast<size_t>(index)];
    AccessorValues out;
    out.type = a.type;
    out.component_type = a.componentType;
    out.normalized = a.normalized;
    out.components = ComponentCount(a.type);
    out.count = a.count;

    const auto list = [](auto names, std::span<const int> values) {
        std::string text;
        for (int v : values) text += fmt::format("{}{}", text.empty() ? "" : ", ", names(v));
        return text;
    };
    if (std::find(rule.types.begin(), rule.types.end(), a.type) == rule.types.end())
        throw ImportError(fmt::format("{}: type {} where {} is expected", who, TypeName(a.type),
                                      list(TypeName, rule.types)));
    const std::span<const int> allowed =
        a.normalized ? rule.normalized_types : rule.component_types;
    if (std::find(allowed.begin(), allowed.end(), a.componentType) == allowed.end()) {
        std::string expected = list(ComponentTypeName, rule.component_types);
        if (!rule.normalized_types.empty())
            expected += fmt::format("{}normalized {}", expected.empty() ? "" : ", or ",
                                    list(ComponentTypeName, rule.normalized_types));
        throw ImportError(fmt::format("{}: component type {}{} where {} is expected", who,
                                      a.normalized ? "normalized " : "",
                                      ComponentTypeName(a.componentType), expected));
    }
    if (a.count == 0)
        throw ImportError(fmt::format("{}: count is 0 (at least 1 is required)", who));

    const size_t component_size = ComponentSize(a.componentType);
    const size_t element_size = component_size * static_cast<size_t>(out.components);
    const size_t components = static_cast<size_t>(out.components);
    // No accessor can hold more elements than a buffer has bytes; checked
    // before any product below can overflow.
    size_t largest_buffer = 0;
    for (const tinygltf::Buffer& b : model.buffers)
        largest_buffer = std::max(largest_buffer, b.data.size());
    // Without a bufferView the elements are zeros (plus any sparse values):
    // nothing bounds their count but memory, so a sane ceiling does.
    constexpr size_t kMaxZeroElements = size_t{1} << 22;
    const bool sparse = a.sparse.isSparse;
    if (a.count > largest_buffer && (a.bufferView >= 0 || a.count > kMaxZeroElements))
        throw ImportError(fmt::format("{}: count {} is larger than any buffer", who, a.count));
    if (!sparse && a.bufferView < 0)
        out.values.assign(a.count * components, 0.0);  // §5.1.1: no bufferView means zeros

    if (a.bufferView >= 0) {
        if (static_cast<size_t>(a.bufferView) >= model.bufferViews.size())
            throw ImportError(fmt::format("{}: bufferView {} does not exist (the file has {})", who,
                                          a.bufferView, model.bufferViews.size()));
        const tinygltf::BufferView& view = model.bufferViews[static_cast<size_t>(a.bufferView)];
        // §3.6.2.1: byteStride is at most 252, which also keeps stride * count in range.
        constexpr size_t kMaxStride = 252;
        const size_t stride = view.byteStride != 0 ? view.byteStride : element_size;
        if (stride > kMaxStride)
            throw ImportError(fmt::format("{}: bufferView {} byteStride {} is larger than {}", who,
                                          a.bufferView, view.byteStride, kMaxStride));
        if (stride < element_size)
            throw ImportError(
                fmt::format("{}: bufferView {} byteStride {} is smaller than one {} {} "
                            "element ({} bytes)",
                            who, a.bufferView, view.byteStride, TypeName(a.type),
                            ComponentTypeName(a.componentType), element_size));
        const size_t span = stride * (a.count - 1) + element_size;
        const unsigned char* bytes = ViewBytes(model, a.bufferView, a.byteOffset, span, who);
        out.values.resize(a.count * components);
        for (size_t e = 0; e < a.count; ++e)
            for (size_t c = 0; c < components; ++c)
                out.values[e * components + c] = DecodeComponent(
                    bytes + e * stride + c * component_size, a.componentType, a.normalized);
    } else if (sparse) {
        out.values.assign(a.count * components, 0.0);
    }

    if (sparse) {
        const auto& s = a.sparse;
        const std::string sparse_who = who + " sparse";
        if (s.count < 1 || static_cast<size_t>(s.count) > a.count)
            throw ImportError(
                fmt::format("{}: sparse count {} must be in 1..{}", who, s.count, a.count));
        const size_t n = static_cast<size_t>(s.count);
        const size_t index_size = ComponentSize(s.indices.componentType);
        if (s.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
            s.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
            s.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
            throw ImportError(
                fmt::format("{} indices: component type {} is not an unsigned integer", who,
                            s.indices.componentType));
        if (s.indices.byteOffset < 0 || s.values.byteOffset < 0)
            throw ImportError(fmt::format("{}: negative byteOffset", sparse_who));
        const unsigned char* indices =
            ViewBytes(model, s.indices.bufferView, static_cast<size_t>(s.indices.byteOffset),
                      n * index_size, sparse_who + " indices");
        const unsigned char* values =
            ViewBytes(model, s.values.bufferView, static_cast<size_t>(s.values.byteOffset),
                      n * element_size, sparse_who + " values");
        int64_t previous = -1;
        for (size_t i = 0; i < n; ++i) {
            const auto target = static_cast<int64_t>(
                DecodeComponent(indices + i * index_size, s.indices.componentType, false));
            if (target <= previous || static_cast<size_t>(target) >= a.count)
                throw ImportError(fmt::format(
                    "{} index {} is {}: sparse indices must increase and stay below count {}",
                    sparse_who, i, target, a.count));
            previous = target;
            for (size_t c = 0; c < components; ++c)
                out.values[static_cast<size_t>(target) * components + c] = DecodeComponent(
                    values + i * element_size + c * component_size, a.componentType, a.normalized);
        }
    }
    return out;
}

}  // namespace smear::gltf
