#pragma once
// Any other animated channel (scale, colour, a scalar): keyed values
// interpolated by step, linear or Catmull-Rom, against a parameter that is
// time or arc length as the scene asks.

#include <vector>

#include <glm/glm.hpp>

namespace smear::anim {

enum class ChannelInterpolation { Step, Linear, CatmullRom };

template <typename T>  // double, glm::dvec3, glm::dvec4
class Channel {
public:
    struct Key {
        double parameter;  // strictly increasing
        T value;
    };
    Channel() = default;
    // Throws AnimError (naming the key) on non-increasing parameters or NaN.
    Channel(std::vector<Key> keys, ChannelInterpolation interpolation);

    // Holds the end values outside the keys.
    T Evaluate(double parameter) const;
    bool empty() const { return keys_.empty(); }
    const std::vector<Key>& keys() const { return keys_; }

private:
    std::vector<Key> keys_;
    ChannelInterpolation interpolation_ = ChannelInterpolation::Linear;
};

extern template class Channel<double>;
extern template class Channel<glm::dvec3>;
extern template class Channel<glm::dvec4>;

}  // namespace smear::anim
