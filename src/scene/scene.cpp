#include "scene/scene.h"

namespace smear::scene {

ShutterInterval ShutterIntervalForFrame(const RenderSettings& settings, int frame) {
    const double nominal = frame / settings.fps;
    const double open_length = settings.shutter / settings.fps;
    switch (settings.shutter_position) {
        case ShutterPosition::Start: return {nominal, nominal + open_length};
        case ShutterPosition::End: return {nominal - open_length, nominal};
        case ShutterPosition::Center: break;
    }
    return {nominal - 0.5 * open_length, nominal + 0.5 * open_length};
}

int Scene::FindObject(const std::string& name) const {
    for (size_t i = 0; i < objects.size(); ++i)
        if (objects[i].name == name) return static_cast<int>(i);
    return -1;
}

anim::Transform Scene::WorldTransform(int object, double time) const {
    anim::Transform world = objects[object].LocalTransform(time);
    // The loader rejects cycles, so walking up the parents terminates.
    for (int p = objects[object].parent; p >= 0; p = objects[p].parent)
        world = anim::Compose(objects[p].LocalTransform(time), world);
    return world;
}

anim::Transform Camera::CameraToWorld(double time) const {
    if (node_chain.empty()) return track.Evaluate(time);
    anim::Transform world = node_chain.front().Evaluate(time);
    for (size_t i = 1; i < node_chain.size(); ++i)
        world = anim::Compose(world, node_chain[i].Evaluate(time));
    return world;
}

}  // namespace smear::scene
