#pragma once
// Wavefront OBJ meshes through tinyobjloader: faces triangulated, vertices
// shared where position, normal and UV indices all agree, the .mtl mapped onto
// smear's four material types.

#include <string>
#include <vector>

#include "scene/scene.h"
#include "util/fileloc.h"

namespace smear::scene {

// Loads `path` (absolute or relative to the working directory) into a Mesh.
// Warnings (tinyobjloader's and our own) are appended to `diagnostics` and do
// not stop loading; on an error the mesh is left empty, the errors are
// appended and false is returned. Every diagnostic names the OBJ (or .mtl)
// file; `display_path` is the name shown in messages.
bool LoadObjMesh(const std::string& path, const std::string& display_path, Mesh* mesh,
                 std::vector<Diagnostic>* diagnostics);

// Same, from OBJ text and optional MTL text (for tests; `mtllib` is ignored).
bool LoadObjMeshFromString(const std::string& obj_text, const std::string& mtl_text,
                           const std::string& display_path, Mesh* mesh,
                           std::vector<Diagnostic>* diagnostics);

// How an .mtl entry becomes a smear material (documented in scenes/README.md):
// Ke > 0 -> emissive (emission = Ke); dissolve d < 1 or illum 4/6/7 -> glass
// (ior = Ni, colour = Tf when given else Kd); PBR Pm >= 0.5 -> metal (colour
// Kd, roughness Pr); Ks brighter than Kd -> metal (colour Ks, roughness from
// Ns); otherwise diffuse (colour Kd).
struct MtlValues {
    std::string name;
    double kd[3] = {0.8, 0.8, 0.8};
    double ks[3] = {0.0, 0.0, 0.0};
    double ke[3] = {0.0, 0.0, 0.0};
    double tf[3] = {1.0, 1.0, 1.0};
    bool has_tf = false;
    double ns = 0.0;
    double ni = 1.5;
    double dissolve = 1.0;
    int illum = 2;
    double pbr_roughness = 0.0;
    double pbr_metallic = 0.0;
};
Material MaterialFromMtl(const MtlValues& mtl);

}  // namespace smear::scene
