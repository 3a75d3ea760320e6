#include "render/device.h"

#include <stdexcept>

namespace smear::render {

const char* EmbreeErrorName(RTCError code) {
    switch (code) {
        case RTC_ERROR_NONE: return "no error";
        case RTC_ERROR_UNKNOWN: return "unknown error";
        case RTC_ERROR_INVALID_ARGUMENT: return "invalid argument";
        case RTC_ERROR_INVALID_OPERATION: return "invalid operation";
        case RTC_ERROR_OUT_OF_MEMORY: return "out of memory";
        case RTC_ERROR_UNSUPPORTED_CPU: return "unsupported CPU";
        case RTC_ERROR_CANCELLED: return "cancelled";
    }
    return "unrecognised error";
}

Device::Device(const std::string& config) {
    device_ = DeviceHandle(rtcNewDevice(config.empty() ? nullptr : config.c_str()));
    if (!device_) {
        // A device that failed to be created reports through the global error.
        throw std::runtime_error(std::string("cannot create the Embree device: ") +
                                 EmbreeErrorName(rtcGetDeviceError(nullptr)));
    }
    // Before anything else, so no later failure goes unreported.
    rtcSetDeviceErrorFunction(device_.get(), &Device::OnError, this);
}

void Device::OnError(void* user, RTCError code, const char* message) {
    auto* self = static_cast<Device*>(user);
    std::lock_guard<std::mutex> lock(self->mutex_);
    if (!self->pending_error_.empty()) self->pending_error_ += "; ";
    self->pending_error_ += std::string(EmbreeErrorName(code)) + ": " + (message ? message : "");
}

void Device::ThrowIfError(const std::string& what) const {
    std::string message;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        message = std::exchange(pending_error_, std::string());
    }
    const RTCError code = rtcGetDeviceError(device_.get());
    if (message.empty() && code != RTC_ERROR_NONE) message = EmbreeErrorName(code);
    if (!message.empty()) throw std::runtime_error("Embree failed while " + what + ": " + message);
}

Device& SharedDevice() {
    static Device device;
    return device;
}

}  // namespace smear::render
