// The Vulkan instance, the chosen physical device, one queue that does graphics + compute +
// transfer, validation, debug labels and the ledger of device memory per named resource.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/result.h"

namespace cs {

struct DeviceInfo {
    uint32_t index = 0;  // position in vkEnumeratePhysicalDevices order (what --device takes)
    std::string name;    // e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
    std::string type;    // "discrete-gpu", "integrated-gpu", "virtual-gpu", "cpu", "other"
    std::string driver;  // driver name and info, e.g. "llvmpipe: Mesa 22.3.6 (LLVM 15.0.6)"
    std::string api_version;  // "1.3.230"
    bool usable = false;      // has Vulkan 1.3 and everything ConeScope needs
    std::string unusable_reason;
};

struct ContextOptions {
    int device_index = -1;    // -1: pick the best usable device (a GPU before a CPU device)
    bool validation = false;  // VK_LAYER_KHRONOS_validation, errors counted and printed
};

// Device memory per named resource, so a user sees what each cascade texture costs.
class MemoryLedger {
public:
    void add(const std::string& name, uint64_t bytes);
    void remove(const std::string& name, uint64_t bytes);
    std::map<std::string, uint64_t> snapshot() const;
    uint64_t total() const;

private:
    mutable std::mutex mutex_;
    std::map<std::string, uint64_t> bytes_;
};

// ASan builds only (make test-sanitize; a no-op otherwise): marks every shared library loaded
// now as never unloaded. The Vulkan loader unloads the driver and layers in vkDestroyInstance,
// GLX its GL driver at exit, so what they leaked came from "<unknown module>" by the time
// LeakSanitizer ran, and no suppression could name it; pinned, .ci/lsan.supp suppresses them
// by library name, while leaks in our own code still fail the test. Context::create calls it
// once the device exists; `conescope gui` once its GL context does.
void pin_loaded_libraries();

class Context {
public:
    static Result<std::unique_ptr<Context>> create(const ContextOptions& options);
    static Result<std::vector<DeviceInfo>> list_devices();
    ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    VkInstance instance() const { return instance_; }
    VkPhysicalDevice physical_device() const { return physical_; }
    VkDevice device() const { return device_; }
    VkQueue queue() const { return queue_; }
    uint32_t queue_family() const { return queue_family_; }
    const DeviceInfo& info() const { return info_; }
    const VkPhysicalDeviceProperties& properties() const { return properties_; }
    double timestamp_period_ns() const { return properties_.limits.timestampPeriod; }
    bool validation_enabled() const { return validation_; }

    // Validation messages of severity error seen so far (tests assert this stays 0).
    uint32_t validation_error_count() const;
    std::vector<std::string> validation_errors() const;

    MemoryLedger& memory() { return memory_; }
    uint32_t find_memory_type(uint32_t type_bits, VkMemoryPropertyFlags required) const;

    // Records with `record` into a one-time command buffer, submits and waits. For uploads,
    // readbacks and set-up, never inside a frame.
    void submit_and_wait(const std::function<void(VkCommandBuffer)>& record);

    // Debug labels and object names (no-ops when VK_EXT_debug_utils is unavailable).
    void begin_label(VkCommandBuffer cmd, const std::string& name) const;
    void end_label(VkCommandBuffer cmd) const;
    void set_name(VkObjectType type, uint64_t handle, const std::string& name) const;

    // Push descriptors (VK_KHR_push_descriptor): passes bind resources per dispatch without
    // descriptor pools or per-frame set juggling.
    PFN_vkCmdPushDescriptorSetKHR cmd_push_descriptor_set = nullptr;

private:
    Context() = default;
    static VKAPI_ATTR VkBool32 VKAPI_CALL debug_callback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                         VkDebugUtilsMessageTypeFlagsEXT types,
                                                         const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                         void* user);

    VkInstance instance_ = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
    VkPhysicalDevice physical_ = VK_NULL_HANDLE;
    VkDevice device_ = VK_NULL_HANDLE;
    VkQueue queue_ = VK_NULL_HANDLE;
    uint32_t queue_family_ = 0;
    VkCommandPool one_time_pool_ = VK_NULL_HANDLE;
    VkPhysicalDeviceProperties properties_{};
    VkPhysicalDeviceMemoryProperties memory_properties_{};
    DeviceInfo info_;
    bool validation_ = false;
    bool debug_utils_ = false;

    PFN_vkCmdBeginDebugUtilsLabelEXT begin_label_ = nullptr;
    PFN_vkCmdEndDebugUtilsLabelEXT end_label_ = nullptr;
    PFN_vkSetDebugUtilsObjectNameEXT set_name_ = nullptr;

    mutable std::mutex validation_mutex_;
    std::vector<std::string> validation_errors_;
    MemoryLedger memory_;
};

}  // namespace cs
