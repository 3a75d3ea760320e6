#include "scene/obj.h"

#include <fmt/format.h>
#include <tiny_obj_loader.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <tuple>

namespace smear::scene {
namespace {

// tinyobjloader returns several messages in one string, one per line.
void AppendMessages(const std::string& text, Severity severity, const std::string& display_path,
                    std::vector<Diagnostic>* diagnostics) {
    std::istringstream lines(text);
    std::string line;
    while (std::getline(lines, line)) {
        while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
        if (line.empty()) continue;
        diagnostics->push_back({severity, {display_path, 0, 0}, line});
    }
}

double MaxComponent(const double c[3]) {
    return std::max({c[0], c[1], c[2]});
}

MtlValues ToMtlValues(const tinyobj::material_t& m) {
    MtlValues v;
    v.name = m.name;
    for (int i = 0; i < 3; ++i) {
        v.kd[i] = m.diffuse[i];
        v.ks[i] = m.specular[i];
        v.ke[i] = m.emission[i];
        v.tf[i] = m.transmittance[i];
    }
    // tinyobjloader zero-initialises Tf, so a zero Tf means "not given".
    v.has_tf = MaxComponent(v.tf) > 0.0;
    v.ns = m.shininess;
    v.ni = m.ior;
    v.dissolve = m.dissolve;
    v.illum = m.illum;
    v.pbr_roughness = m.roughness;
    v.pbr_metallic = m.metallic;
    return v;
}

Material DefaultMaterial() {
    Material m;
    m.name = "default";
    return m;
}

bool BuildMesh(const tinyobj::ObjReader& reader, const std::string& display_path, Mesh* mesh,
               std::vector<Diagnostic>* diagnostics) {
    const tinyobj::attrib_t& attrib = reader.GetAttrib();
    const auto& shapes = reader.GetShapes();
    const auto& mtls = reader.GetMaterials();

    bool all_normals = true, any_normals = false, all_uvs = true, any_uvs = false;
    size_t triangle_count = 0;
    for (const auto& shape : shapes) {
        for (const tinyobj::index_t& index : shape.mesh.indices) {
            bool has_normal = index.normal_index >= 0;
            bool has_uv = index.texcoord_index >= 0;
            all_normals = all_normals && has_normal;
            any_normals = any_normals || has_normal;
            all_uvs = all_uvs && has_uv;
            any_uvs = any_uvs || has_uv;
        }
        for (unsigned char n : shape.mesh.num_face_vertices) {
            if (n != 3) {
                diagnostics->push_back({Severity::Error,
                                        {display_path, 0, 0},
                                        fmt::format("shape \"{}\" has a face of {} vertices after "
                                                    "triangulation",
                                                    shape.name, static_cast<int>(n))});
                return false;
            }
        }
        triangle_count += shape.mesh.num_face_vertices.size();
    }
    if (triangle_count == 0) {
        diagnostics->push_back({Severity::Error, {display_path, 0, 0}, "the mesh has no faces"});
        return false;
    }
    const bool keep_normals = any_normals && all_normals;
    const bool keep_uvs = any_uvs && all_uvs;
    if (any_normals && !all_normals)
        diagnostics->push_back({Severity::Warning,
                                {display_path, 0, 0},
                                "normals are given for only some faces; ignoring all normals"});
    if (any_uvs && !all_uvs)
        diagnostics->push_back(
            {Severity::Warning,
             {display_path, 0, 0},
             "texture coordinates are given for only some faces; ignoring them"});

    const size_t position_count = attrib.vertices.size() / 3;
    for (size_t i = 0; i < attrib.vertices.size(); ++i) {
        if (!std::isfinite(attrib.vertices[i])) {
            diagnostics->push_back(
                {Severity::Error,
                 {display_path, 0, 0},
                 fmt::format("vertex {} has a non-finite coordinate", i / 3 + 1)});
            return false;
        }
    }

    // NaN or Inf in a normal, a texture coordinate or an .mtl value would
    // reach the shading as NaN samples: rejected like a vertex.
    for (size_t i = 0; i < attrib.normals.size(); ++i) {
        if (!std::isfinite(attrib.normals[i])) {
            diagnostics->push_back(
                {Severity::Error,
                 {display_path, 0, 0},
                 fmt::format("normal {} has a non-finite component", i / 3 + 1)});
            return false;
        }
    }
    for (size_t i = 0; i < attrib.texcoords.size(); ++i) {
        if (!std::isfinite(attrib.texcoords[i])) {
            diagnostics->push_back(
                {Severity::Error,
                 {display_path, 0, 0},
                 fmt::format("texture coordinate {} has a non-finite component", i / 2 + 1)});
            return false;
        }
    }
    for (const auto& m : mtls) {
        const MtlValues v = ToMtlValues(m);
        const std::pair<const char*, bool> fields[] = {
            {"Kd", std::isfinite(v.kd[0] + v.kd[1] + v.kd[2])},
            {"Ks", std::isfinite(v.ks[0] + v.ks[1] + v.ks[2])},
            {"Ke", std::isfinite(v.ke[0] + v.ke[1] + v.ke[2])},
            {"Tf", std::isfinite(v.tf[0] + v.tf[1] + v.tf[2])},
            {"Ns", std::isfinite(v.ns)},
            {"Ni", std::isfinite(v.ni)},
            {"d", std::isfinite(v.dissolve)},
            {"Pr", std::isfinite(v.pbr_roughness)},
            {"Pm", std::isfinite(v.pbr_metallic)},
        };
        for (const auto& [field, finite] : fields) {
            if (!finite) {
                diagnostics->push_back(
                    {Severity::Error,
                     {display_path, 0, 0},
                     fmt::format(".mtl material \"{}\": {} is not finite", v.name, field)});
                return false;
            }
        }
    }

    // Materials: the .mtl's entries in order, then a default for faces without one.
    mesh->materials.clear();
    for (const auto& m : mtls) mesh->materials.push_back(MaterialFromMtl(ToMtlValues(m)));
    int default_material = -1;
    auto default_index = [&]() {
        if (default_material < 0) {
            default_material = static_cast<int>(mesh->materials.size());
            mesh->materials.push_back(DefaultMaterial());
        }
        return default_material;
    };

    // A vertex is shared only when position, normal and UV indices all agree.
    std::map<std::tuple<int, int, int>, uint32_t> vertex_ids;
    mesh->indices.reserve(triangle_count * 3);
    mesh->triangle_materials.reserve(triangle_count);
    for (const auto& shape : shapes) {
        const auto& indices = shape.mesh.indices;
        for (size_t face = 0; face < shape.mesh.num_face_vertices.size(); ++face) {
            for (int corner = 0; corner < 3; ++corner) {
                const tinyobj::index_t& index = indices[face * 3 + static_cast<size_t>(corner)];
                if (index.vertex_index < 0 ||
                    static_cast<size_t>(index.vertex_index) >= position_count) {
                    diagnostics->push_back(
                        {Severity::Error,
                         {display_path, 0, 0},
                         fmt::format("shape \"{}\" face {} refers to vertex {} but the file has {}",
                                     shape.name, face + 1, index.vertex_index + 1,
                                     position_count)});
                    return false;
                }
                const int normal = keep_normals ? index.normal_index : -1;
                const int uv = keep_uvs ? index.texcoord_index : -1;
                if ((normal >= 0 && static_cast<size_t>(normal) * 3 + 2 >= attrib.normals.size()) ||
                    (uv >= 0 && static_cast<size_t>(uv) * 2 + 1 >= attrib.texcoords.size())) {
                    diagnostics->push_back(
                        {Severity::Error,
                         {display_path, 0, 0},
                         fmt::format("shape \"{}\" face {} refers to a normal or "
                                     "texture coordinate the file does not have",
                                     shape.name, face + 1)});
                    return false;
                }
                auto key = std::make_tuple(index.vertex_index, normal, uv);
                auto [it, inserted] =
                    vertex_ids.try_emplace(key, static_cast<uint32_t>(mesh->positions.size()));
                if (inserted) {
                    const size_t v = static_cast<size_t>(index.vertex_index) * 3;
                    mesh->positions.emplace_back(attrib.vertices[v], attrib.vertices[v + 1],
                                                 attrib.vertices[v + 2]);
                    if (keep_normals) {
                        const size_t n = static_cast<size_t>(normal) * 3;
                        mesh->normals.emplace_back(attrib.normals[n], attrib.normals[n + 1],
                                                   attrib.normals[n + 2]);
                    }
                    if (keep_uvs) {
                        const size_t t = static_cast<size_t>(uv) * 2;
                        mesh->uvs.emplace_back(attrib.texcoords[t], attrib.texcoords[t + 1]);
                    }
                }
                mesh->indices.push_back(it->second);
            }
            int material_id =
                face < shape.mesh.material_ids.size() ? shape.mesh.material_ids[face] : -1;
            if (material_id < 0 || static_cast<size_t>(material_id) >= mtls.size())
                material_id = default_index();
            mesh->triangle_materials.push_back(material_id);
        }
    }
    if (mesh->materials.empty()) default_index();

    mesh->bounds_lower = mesh->positions.front();
    mesh->bounds_upper = mesh->positions.front();
    for (const glm::vec3& p : mesh->positions) {
        mesh->bounds_lower = glm::min(mesh->bounds_lower, p);
        mesh->bounds_upper = glm::max(mesh->bounds_upper, p);
    }
    return true;
}

bool Finish(bool parsed, const tinyobj::ObjReader& reader, const std::string& display_path,
            Mesh* mesh, std::vector<Diagnostic>* diagnostics) {
    AppendMessages(reader.Warning(), Severity::Warning, display_path, diagnostics);
    AppendMessages(reader.Error(), Severity::Error, display_path, diagnostics);
    if (!parsed) {
        if (reader.Error().empty())
            diagnostics->push_back(
                {Severity::Error, {display_path, 0, 0}, "could not read the OBJ file"});
        return false;
    }
    Mesh built;
    built.path = mesh->path;
    if (!BuildMesh(reader, display_path, &built, diagnostics)) return false;
    *mesh = std::move(built);
    return true;
}

}  // namespace

Material MaterialFromMtl(const MtlValues& mtl) {
    Material m;
    m.name = mtl.name;
    auto rgb = [](const double c[3]) { return glm::dvec3(c[0], c[1], c[2]); };
    if (MaxComponent(mtl.ke) > 0.0) {
        m.type = Material::Type::Emissive;
        m.emission = rgb(mtl.ke);
        m.color = rgb(mtl.kd);
    } else if (mtl.dissolve < 1.0 || mtl.illum == 4 || mtl.illum == 6 || mtl.illum == 7) {
        m.type = Material::Type::Glass;
        m.color = mtl.has_tf ? rgb(mtl.tf) : rgb(mtl.kd);
        // tinyobjloader defaults Ni to 1; a glass of index 1 would be invisible.
        m.ior = mtl.ni > 1.0 ? mtl.ni : 1.5;
    } else if (mtl.pbr_metallic >= 0.5) {
        m.type = Material::Type::Metal;
        m.color = rgb(mtl.kd);
        m.roughness = std::clamp(mtl.pbr_roughness, 0.0, 1.0);
    } else if (MaxComponent(mtl.ks) > MaxComponent(mtl.kd)) {
        m.type = Material::Type::Metal;
        m.color = rgb(mtl.ks);
        // Phong exponent to Beckmann/GGX alpha (Walter et al. 2007):
        // alpha = sqrt(2 / (Ns + 2)); smear's roughness is sqrt(alpha).
        m.roughness = std::clamp(std::pow(2.0 / (std::max(mtl.ns, 0.0) + 2.0), 0.25), 0.0, 1.0);
    } else {
        m.type = Material::Type::Diffuse;
        m.color = rgb(mtl.kd);
    }
    m.color = glm::clamp(m.color, 0.0, 1.0);
    return m;
}

bool LoadObjMesh(const std::string& path, const std::string& display_path, Mesh* mesh,
                 std::vector<Diagnostic>* diagnostics) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
        diagnostics->push_back({Severity::Error, {display_path, 0, 0}, "no such file"});
        return false;
    }
    tinyobj::ObjReaderConfig config;
    config.triangulate = true;
    config.vertex_color = false;
    tinyobj::ObjReader reader;
    mesh->path = path;
    const bool parsed = reader.ParseFromFile(path, config);
    return Finish(parsed, reader, display_path, mesh, diagnostics);
}

bool LoadObjMeshFromString(const std::string& obj_text, const std::string& mtl_text,
                           const std::string& display_path, Mesh* mesh,
                           std::vector<Diagnostic>* diagnostics) {
    tinyobj::ObjReaderConfig config;
    config.triangulate = true;
    config.vertex_color = false;
    tinyobj::ObjReader reader;
    mesh->path = display_path;
    const bool parsed = reader.ParseFromString(obj_text, mtl_text, config);
    return Finish(parsed, reader, display_path, mesh, diagnostics);
}

}  // namespace smear::scene
