#pragma once
// The process's one Embree device and RAII owners for Embree handles.
// Embree reports errors through a callback, from inside C code that cannot
// unwind, so the callback only records the message; the C++ side calls
// ThrowIfError() after each operation that may fail (commits, creation).

#include <embree3/rtcore.h>

#include <mutex>
#include <string>
#include <utility>

namespace smear::render {

// Owns one reference to an Embree handle (RTCDevice, RTCScene, RTCGeometry).
template <typename Handle, void (*Release)(Handle)>
class EmbreeHandle {
public:
    EmbreeHandle() = default;
    explicit EmbreeHandle(Handle h) : handle_(h) {}
    EmbreeHandle(const EmbreeHandle&) = delete;
    EmbreeHandle& operator=(const EmbreeHandle&) = delete;
    EmbreeHandle(EmbreeHandle&& other) noexcept : handle_(std::exchange(other.handle_, nullptr)) {}
    EmbreeHandle& operator=(EmbreeHandle&& other) noexcept {
        if (this != &other) {
            Reset();
            handle_ = std::exchange(other.handle_, nullptr);
        }
        return *this;
    }
    ~EmbreeHandle() { Reset(); }

    Handle get() const { return handle_; }
    explicit operator bool() const { return handle_ != nullptr; }
    void Reset() {
        if (handle_) Release(handle_);
        handle_ = nullptr;
    }

private:
    Handle handle_ = nullptr;
};

using DeviceHandle = EmbreeHandle<RTCDevice, rtcReleaseDevice>;
using SceneHandle = EmbreeHandle<RTCScene, rtcReleaseScene>;
using GeometryHandle = EmbreeHandle<RTCGeometry, rtcReleaseGeometry>;

class Device {
public:
    // `config` is Embree's device configuration string ("" = defaults).
    explicit Device(const std::string& config = "");
    Device(const Device&) = delete;
    Device& operator=(const Device&) = delete;

    RTCDevice get() const { return device_.get(); }

    // Throws std::runtime_error naming `what` and Embree's message when the
    // error callback fired (or rtcGetDeviceError reports one) since the last check.
    void ThrowIfError(const std::string& what) const;

private:
    static void OnError(void* user, RTCError code, const char* message);

    mutable std::mutex mutex_;
    mutable std::string pending_error_;
    DeviceHandle device_;
};

// The device every renderer in this process shares: Embree keeps its thread
// pool and memory per device, so a second device would only duplicate them.
Device& SharedDevice();

const char* EmbreeErrorName(RTCError code);

}  // namespace smear::render
