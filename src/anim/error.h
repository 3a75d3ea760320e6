#pragma once
#include <stdexcept>
#include <string>

namespace smear::anim {

// Bad input to the animation library (non-increasing key times, zero-length
// quaternions, NaN, too few keys). Carries the offending key's index so the
// scene loader can point at the key's line in the file.
class AnimError : public std::invalid_argument {
public:
    explicit AnimError(const std::string& message, int key_index = -1)
        : std::invalid_argument(message), key_index_(key_index) {}
    int key_index() const { return key_index_; }  // -1 when no single key is at fault

private:
    int key_index_;
};

}  // namespace smear::anim
