#pragma once
// Emissive mesh triangles as lights. Next-event estimation samples a point on
// one of them, so a lamp modelled as an emissive quad (an OBJ panel, a glTF
// emissive material) is found by shadow rays from every shading point, not
// only by the few BSDF rays that happen to hit it; MIS against BSDF sampling
// keeps large, nearby emitters clean too.
//
// A triangle is chosen with probability proportional to its emitted power
// (luminance of the emission x world area at the shutter's centre) and a
// point on it uniformly by area. The triangle is placed in the world at the
// ray's time by the instance transform Embree interpolates, so a moving lamp
// lights the scene from where Embree sees it. Emission is two-sided, as the
// integrator adds it for a hit on either face.

#include <glm/glm.hpp>
#include <optional>
#include <vector>

#include "render/embree_scene.h"
#include "render/sampling.h"
#include "scene/scene.h"

namespace smear::render {

class MaterialTable;  // integrator.h

struct EmitterSample {
    glm::dvec3 wi;        // world, unit, from the shading point towards the triangle
    double distance;      // to the sampled point
    glm::dvec3 radiance;  // the triangle's emission
    double pdf;           // solid angle, including the choice of the triangle
};

class EmissiveTriangles {
public:
    // Every triangle of every rendered object whose material emits.
    EmissiveTriangles(const scene::Scene& scene, const MaterialTable& materials,
                      const FrameGeometry& geometry);

    bool empty() const { return emitters_.empty(); }
    // Sum over triangles of 2 pi L A (W, luminance-weighted; both faces emit):
    // comparable with sphere lights' power when choosing between kinds.
    double TotalPower() const { return total_power_; }

    static constexpr size_t kMaxObjectsChosenPerPoint = 64;
    // The choice among emissive objects for one shading point: each object by
    // PointImportance (lights.h) of its power bounded by a sphere around its
    // triangles at the shutter's centre; within an object, triangles by
    // power. With more emissive objects than kMaxObjectsChosenPerPoint, by
    // power alone (and `importance` from one sphere around them all).
    struct Choice {
        bool per_point = false;
        double importance = 0.0;  // of all the emitters at the point (how the
                                  // integrator weighs them against sphere lights)
        double probability[kMaxObjectsChosenPerPoint];
    };
    // n is the normal on wo's side, or 0 for no surface.
    void Choose(const glm::dvec3& p, const glm::dvec3& n, Choice* choice) const;

    // A point on one triangle as seen from p at shutter fraction `time`;
    // nullopt when the sampled point is seen edge-on or coincides with p.
    std::optional<EmitterSample> Sample(const Choice& choice, const glm::dvec3& p, double u_choice,
                                        glm::dvec2 u, double time) const;
    // The solid-angle density with which Sample() from p produces the
    // direction to `hit`, a point on an emissive triangle found by a ray from
    // p at `time`; 0 for a triangle that is not an emitter.
    double Pdf(const Choice& choice, const glm::dvec3& p, const SurfaceHit& hit, double time) const;
    // The same with every object chosen by power.
    std::optional<EmitterSample> Sample(const glm::dvec3& p, double u_choice, glm::dvec2 u,
                                        double time) const {
        return Sample(by_power_, p, u_choice, u, time);
    }
    double Pdf(const glm::dvec3& p, const SurfaceHit& hit, double time) const {
        return Pdf(by_power_, p, hit, time);
    }

private:
    struct Emitter {
        int object;
        unsigned primitive;
        glm::dvec3 emission;
        double weight;  // choice within its object: luminance x area
    };
    struct Group {               // one emissive object
        int first = 0;           // its first triangle in emitters_
        double weight = 0.0;     // sum of its emitters' weights
        glm::dvec3 centre{0.0};  // bounding sphere at the shutter's centre
        double radius = 0.0;
        PiecewiseConstant1D triangles;
    };
    struct WorldTriangle {
        glm::dvec3 p0, p1, p2;
    };
    WorldTriangle Place(const Emitter& e, double time) const;
    double GroupProbability(const Choice& choice, int group) const;
    // The solid-angle pdf of `point` on triangle t seen from p, given t.
    static double PointPdf(const WorldTriangle& t, const glm::dvec3& p, const glm::dvec3& point);

    const scene::Scene* scene_;
    const FrameGeometry* geometry_;
    std::vector<Emitter> emitters_;
    std::vector<WorldTriangle> static_world_;  // by emitter: world vertices if its object is static
    std::vector<Group> groups_;
    std::vector<int> group_of_object_;  // -1: no emitters
    PiecewiseConstant1D group_by_power_;
    Choice by_power_;
    double total_weight_ = 0.0;
    double total_power_ = 0.0;
    glm::dvec3 bounds_centre_{0.0};  // around every emitter
    double bounds_radius_ = 0.0;
    // By object: emitter index of each primitive (-1: not emissive); empty
    // for objects without emitters.
    std::vector<std::vector<int>> emitter_of_primitive_;
    // By object: the object-to-world transform when it does not move in the
    // frame (so most lamps cost no transform lookup), else nullopt.
    std::vector<std::optional<glm::dmat4>> static_transforms_;
};

}  // namespace smear::render
