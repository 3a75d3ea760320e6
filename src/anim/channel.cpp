#include "anim/channel.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "anim/error.h"

namespace smear::anim {
namespace {

bool IsFinite(double v) {
    return std::isfinite(v);
}
template <int N>
bool IsFinite(const glm::vec<N, double>& v) {
    for (int i = 0; i < N; ++i)
        if (!std::isfinite(v[i])) return false;
    return true;
}

std::string Describe(double v) {
    std::ostringstream out;
    out << v;
    return out.str();
}
template <int N>
std::string Describe(const glm::vec<N, double>& v) {
    std::ostringstream out;
    out << "(";
    for (int i = 0; i < N; ++i) out << (i ? ", " : "") << v[i];
    out << ")";
    return out.str();
}

// Tangent dv/dp at key i of the non-uniform (time-aware) Catmull-Rom spline:
// the derivative of the parabola through keys i-1, i, i+1 at their actual
// parameters (the Barry-Goldman form with knots = parameters),
//   (h_after m_before + h_before m_after) / (h_before + h_after)
// where m are the chord slopes. Unlike the uniform-in-index form it is C1 in
// the parameter itself and does not overshoot next to a short interval: a
// steep slope over a short interval is weighted by the other, longer one.
// Ends reflect a phantom key, which makes the end tangent the end chord's slope.
template <typename T>
T TimeAwareTangent(const std::vector<typename Channel<T>::Key>& keys, std::size_t i) {
    const std::size_t last = keys.size() - 1;
    if (i == 0) return (keys[1].value - keys[0].value) / (keys[1].parameter - keys[0].parameter);
    if (i == last)
        return (keys[last].value - keys[last - 1].value) /
               (keys[last].parameter - keys[last - 1].parameter);
    const double h_before = keys[i].parameter - keys[i - 1].parameter;
    const double h_after = keys[i + 1].parameter - keys[i].parameter;
    const T slope_before = (keys[i].value - keys[i - 1].value) / h_before;
    const T slope_after = (keys[i + 1].value - keys[i].value) / h_after;
    return (h_after * slope_before + h_before * slope_after) / (h_before + h_after);
}

}  // namespace

template <typename T>
Channel<T>::Channel(std::vector<Key> keys, ChannelInterpolation interpolation)
    : keys_(std::move(keys)), interpolation_(interpolation) {
    for (std::size_t i = 0; i < keys_.size(); ++i) {
        const int index = static_cast<int>(i);
        const std::string where = "channel key " + std::to_string(i) + ": ";
        if (!std::isfinite(keys_[i].parameter))
            throw AnimError(where + "parameter " + Describe(keys_[i].parameter) + " is not finite",
                            index);
        if (!IsFinite(keys_[i].value))
            throw AnimError(where + "value " + Describe(keys_[i].value) + " is not finite", index);
        if (i > 0 && !(keys_[i].parameter > keys_[i - 1].parameter))
            throw AnimError(where + "parameter " + Describe(keys_[i].parameter) +
                                " must be greater than the previous key's " +
                                Describe(keys_[i - 1].parameter),
                            index);
    }
}

template <typename T>
T Channel<T>::Evaluate(double parameter) const {
    if (keys_.empty()) throw AnimError("Channel::Evaluate called on a channel with no keys");
    if (!(parameter > keys_.front().parameter)) return keys_.front().value;
    if (parameter >= keys_.back().parameter) return keys_.back().value;
    // The key interval [p_i, p_{i+1}) holding the parameter.
    const auto after = std::upper_bound(keys_.begin(), keys_.end(), parameter,
                                        [](double p, const Key& key) { return p < key.parameter; });
    const std::size_t i = static_cast<std::size_t>(after - keys_.begin()) - 1;
    const Key& k0 = keys_[i];
    const Key& k1 = keys_[i + 1];
    const double h = k1.parameter - k0.parameter;
    const double u = (parameter - k0.parameter) / h;
    switch (interpolation_) {
        case ChannelInterpolation::Step:
            return k0.value;
        case ChannelInterpolation::Linear:
            return (1.0 - u) * k0.value + u * k1.value;
        case ChannelInterpolation::CatmullRom: {
            const T m0 = h * TimeAwareTangent<T>(keys_, i);
            const T m1 = h * TimeAwareTangent<T>(keys_, i + 1);
            const double u2 = u * u, u3 = u2 * u;
            return (2.0 * u3 - 3.0 * u2 + 1.0) * k0.value + (u3 - 2.0 * u2 + u) * m0 +
                   (-2.0 * u3 + 3.0 * u2) * k1.value + (u3 - u2) * m1;
        }
    }
    return k0.value;
}

template class Channel<double>;
template class Channel<glm::dvec3>;
template class Channel<glm::dvec4>;

}  // namespace smear::anim
