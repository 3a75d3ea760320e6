#include "scene/obj.h"

#include <gtest/gtest.h>

#include <cmath>

namespace smear::scene {
namespace {

TEST(ObjMesh, TriangulatesQuadsAndKeepsNormalsAndUvs) {
    // A unit quad in z = 0 split by tinyobjloader into two triangles, and a
    // triangle sharing one corner (same v/vt/vn) that must reuse the vertex.
    const std::string obj =
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\n"
        "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0\n"
        "vn 0 0 1\n"
        "f 1/1/1 2/2/1 3/3/1 4/4/1\n"
        "f 2/2/1 5/5/1 3/3/1\n";
    Mesh mesh;
    std::vector<Diagnostic> messages;
    ASSERT_TRUE(LoadObjMeshFromString(obj, "", "quad.obj", &mesh, &messages)) << messages.size();
    EXPECT_EQ(mesh.TriangleCount(), 3u);
    EXPECT_EQ(mesh.positions.size(), 5u);  // 4 quad corners + 1, shared corners reused
    ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
    ASSERT_EQ(mesh.uvs.size(), mesh.positions.size());
    for (const glm::vec3& n : mesh.normals) EXPECT_EQ(n, glm::vec3(0, 0, 1));
    EXPECT_EQ(mesh.bounds_lower, glm::vec3(0, 0, 0));
    EXPECT_EQ(mesh.bounds_upper, glm::vec3(2, 1, 0));
    // Every triangle's corners are distinct vertices of the mesh.
    for (size_t t = 0; t < mesh.TriangleCount(); ++t) {
        EXPECT_NE(mesh.indices[3 * t], mesh.indices[3 * t + 1]);
        EXPECT_NE(mesh.indices[3 * t + 1], mesh.indices[3 * t + 2]);
        for (int k = 0; k < 3; ++k)
            EXPECT_LT(mesh.indices[3 * t + static_cast<size_t>(k)], mesh.positions.size());
    }
    // No .mtl: one default material for every triangle.
    ASSERT_EQ(mesh.materials.size(), 1u);
    for (int m : mesh.triangle_materials) EXPECT_EQ(m, 0);
}

TEST(ObjMesh, DropsNormalsGivenForOnlySomeFacesWithAWarning) {
    const std::string obj =
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\nf 2 4 3\n";
    Mesh mesh;
    std::vector<Diagnostic> messages;
    ASSERT_TRUE(LoadObjMeshFromString(obj, "", "partial.obj", &mesh, &messages));
    EXPECT_TRUE(mesh.normals.empty());
    ASSERT_EQ(messages.size(), 1u);
    EXPECT_EQ(messages[0].severity, Severity::Warning);
    EXPECT_EQ(messages[0].loc.file, "partial.obj");
    EXPECT_NE(messages[0].message.find("normals"), std::string::npos);
}

TEST(ObjMesh, ErrorsNameTheFile) {
    struct Case {
        const char* what;
        std::string obj;
        const char* message_part;
    };
    const Case cases[] = {
        {"no faces", "v 0 0 0\nv 1 0 0\n", "no faces"},
        {"vertex index out of range", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", "refers to vertex 9"},
        // tinyobjloader reads 1e400 as infinity (it does not parse "nan").
        {"non-finite vertex", "v 0 0 0\nv 1 0 1e400\nv 0 1 0\nf 1 2 3\n", "non-finite"},
    };
    for (const Case& c : cases) {
        Mesh mesh;
        std::vector<Diagnostic> messages;
        EXPECT_FALSE(LoadObjMeshFromString(c.obj, "", "bad.obj", &mesh, &messages)) << c.what;
        ASSERT_FALSE(messages.empty()) << c.what;
        bool found = false;
        for (const Diagnostic& d : messages)
            if (d.severity == Severity::Error && d.loc.file == "bad.obj" &&
                d.message.find(c.message_part) != std::string::npos)
                found = true;
        EXPECT_TRUE(found) << c.what;
        EXPECT_EQ(mesh.TriangleCount(), 0u) << c.what;
    }
}

TEST(ObjMesh, MissingFileIsAnError) {
    Mesh mesh;
    std::vector<Diagnostic> messages;
    EXPECT_FALSE(LoadObjMesh("/nonexistent/dir/none.obj", "none.obj", &mesh, &messages));
    ASSERT_EQ(messages.size(), 1u);
    EXPECT_EQ(messages[0].ToString(), "none.obj: error: no such file");
}

TEST(ObjMesh, MtlEntriesMapToSmearMaterials) {
    // With text input tinyobjloader reads the given MTL text at the mtllib line.
    const std::string obj =
        "mtllib mat.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"
        "usemtl red\nf 1 2 3\nusemtl chrome\nf 1 2 3\nusemtl window\nf 1 2 3\nusemtl lamp\nf 1 2 "
        "3\n"
        "usemtl brushed\nf 1 2 3\n";
    const std::string mtl =
        "newmtl red\nKd 0.8 0.1 0.1\nKs 0.04 0.04 0.04\n"
        "newmtl chrome\nKd 0.1 0.1 0.1\nKs 0.9 0.9 0.9\nNs 98\n"
        "newmtl window\nKd 0.9 0.95 1\nd 0.2\nNi 1.45\n"
        "newmtl lamp\nKd 1 1 1\nKe 4 3 2\n"
        "newmtl brushed\nKd 0.7 0.6 0.5\nPm 1\nPr 0.35\n";
    Mesh mesh;
    std::vector<Diagnostic> messages;
    ASSERT_TRUE(LoadObjMeshFromString(obj, mtl, "mat.obj", &mesh, &messages));
    ASSERT_EQ(mesh.materials.size(), 5u);
    const auto& m = mesh.materials;
    // tinyobjloader parses .mtl numbers in single precision: within one float
    // ulp (6e-8 near 1) of the decimal written.
    constexpr double kMtl = 1.2e-7;
    auto near3 = [&](const glm::dvec3& got, const glm::dvec3& want) {
        for (int i = 0; i < 3; ++i)
            EXPECT_NEAR(got[i], want[i], kMtl * std::max(1.0, std::abs(want[i])));
    };
    EXPECT_EQ(m[0].name, "red");
    EXPECT_EQ(m[0].type, Material::Type::Diffuse);
    near3(m[0].color, glm::dvec3(0.8, 0.1, 0.1));
    EXPECT_EQ(m[1].type, Material::Type::Metal);
    near3(m[1].color, glm::dvec3(0.9));
    // Ns 98: alpha = sqrt(2 / 100), roughness = sqrt(alpha) = 0.02^(1/4).
    EXPECT_NEAR(m[1].roughness, 0.37606030930863937, 1e-15);  // one rounding in pow
    EXPECT_EQ(m[2].type, Material::Type::Glass);
    EXPECT_NEAR(m[2].ior, 1.45, kMtl * 1.45);
    EXPECT_EQ(m[3].type, Material::Type::Emissive);
    near3(m[3].emission, glm::dvec3(4, 3, 2));
    EXPECT_EQ(m[4].type, Material::Type::Metal);
    EXPECT_NEAR(m[4].roughness, 0.35, kMtl);
    EXPECT_EQ(mesh.triangle_materials, (std::vector<int>{0, 1, 2, 3, 4}));
}

}  // namespace
}  // namespace smear::scene
