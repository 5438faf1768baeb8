#include "core/vk/context.h"

#include <algorithm>
#include <cstdio>
#include <cstring>

#if defined(__SANITIZE_ADDRESS__)
#include <dlfcn.h>
#include <link.h>
#endif

#include "core/check.h"

namespace cs {

const char* vk_result_name(VkResult result) {
    switch (result) {
#define CS_CASE(x) \
    case x:        \
        return #x;
        CS_CASE(VK_SUCCESS)
        CS_CASE(VK_NOT_READY)
        CS_CASE(VK_TIMEOUT)
        CS_CASE(VK_INCOMPLETE)
        CS_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
        CS_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
        CS_CASE(VK_ERROR_INITIALIZATION_FAILED)
        CS_CASE(VK_ERROR_DEVICE_LOST)
        CS_CASE(VK_ERROR_MEMORY_MAP_FAILED)
        CS_CASE(VK_ERROR_LAYER_NOT_PRESENT)
        CS_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
        CS_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
        CS_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
        CS_CASE(VK_ERROR_TOO_MANY_OBJECTS)
        CS_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
#undef CS_CASE
        default:
            return "VkResult error";
    }
}

// ---- MemoryLedger ----------------------------------------------------------------------------

void MemoryLedger::add(const std::string& name, uint64_t bytes) {
    std::lock_guard lock(mutex_);
    bytes_[name] += bytes;
}

void MemoryLedger::remove(const std::string& name, uint64_t bytes) {
    std::lock_guard lock(mutex_);
    auto it = bytes_.find(name);
    if (it == bytes_.end()) return;
    it->second -= std::min(it->second, bytes);
    if (it->second == 0) bytes_.erase(it);
}

std::map<std::string, uint64_t> MemoryLedger::snapshot() const {
    std::lock_guard lock(mutex_);
    return bytes_;
}

uint64_t MemoryLedger::total() const {
    std::lock_guard lock(mutex_);
    uint64_t sum = 0;
    for (const auto& [name, bytes] : bytes_) sum += bytes;
    return sum;
}

// ---- device choice ---------------------------------------------------------------------------

namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

const char* device_type_name(VkPhysicalDeviceType type) {
    switch (type) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete-gpu";
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated-gpu";
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual-gpu";
        case VK_PHYSICAL_DEVICE_TYPE_CPU: return "cpu";
        default: return "other";
    }
}

// Higher is preferred: a real GPU first, lavapipe (a CPU device) last.
int device_type_rank(VkPhysicalDeviceType type) {
    switch (type) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 4;
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 3;
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
        case VK_PHYSICAL_DEVICE_TYPE_CPU: return 1;
        default: return 0;
    }
}

std::string version_string(uint32_t v) {
    return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) + "." +
           std::to_string(VK_API_VERSION_PATCH(v));
}

bool has_extension(VkPhysicalDevice device, const char* name) {
    uint32_t count = 0;
    vkEnumerateDeviceExtensionProperties(device, nullptr, &count, nullptr);
    std::vector<VkExtensionProperties> extensions(count);
    vkEnumerateDeviceExtensionProperties(device, nullptr, &count, extensions.data());
    for (const auto& e : extensions)
        if (std::strcmp(e.extensionName, name) == 0) return true;
    return false;
}

int find_queue_family(VkPhysicalDevice device) {
    uint32_t count = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(device, &count, nullptr);
    std::vector<VkQueueFamilyProperties> families(count);
    vkGetPhysicalDeviceQueueFamilyProperties(device, &count, families.data());
    for (uint32_t i = 0; i < count; ++i) {
        const VkQueueFlags need = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
        if ((families[i].queueFlags & need) == need && families[i].timestampValidBits > 0) return int(i);
    }
    return -1;
}

bool supports_storage_image(VkPhysicalDevice device, VkFormat format) {
    VkFormatProperties p{};
    vkGetPhysicalDeviceFormatProperties(device, format, &p);
    return (p.optimalTilingFeatures & VK_FORMAT_FEATURE_STORAGE_IMAGE_BIT) != 0;
}

DeviceInfo describe(uint32_t index, VkPhysicalDevice device) {
    VkPhysicalDeviceDriverProperties driver{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
    VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &driver};
    vkGetPhysicalDeviceProperties2(device, &props);

    VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f13};
    vkGetPhysicalDeviceFeatures2(device, &features);

    DeviceInfo info;
    info.index = index;
    info.name = props.properties.deviceName;
    info.type = device_type_name(props.properties.deviceType);
    info.driver = std::string(driver.driverName) + ": " + driver.driverInfo;
    info.api_version = version_string(props.properties.apiVersion);
    if (props.properties.apiVersion < VK_API_VERSION_1_3)
        info.unusable_reason = "needs Vulkan 1.3, has " + info.api_version;
    else if (!f13.dynamicRendering || !f13.synchronization2)
        info.unusable_reason = "lacks dynamicRendering or synchronization2";
    else if (!props.properties.limits.timestampComputeAndGraphics)
        info.unusable_reason = "lacks timestampComputeAndGraphics (no per-pass GPU timings)";
    else if (!features.features.fragmentStoresAndAtomics || !features.features.depthClamp)
        info.unusable_reason = "lacks fragmentStoresAndAtomics or depthClamp (voxelization)";
    else if (!supports_storage_image(device, VK_FORMAT_B10G11R11_UFLOAT_PACK32))
        info.unusable_reason = "lacks storage images of B10G11R11_UFLOAT (the specular and subsurface radiance)";
    else if (!has_extension(device, VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME))
        info.unusable_reason = "lacks VK_KHR_push_descriptor";
    else if (find_queue_family(device) < 0)
        info.unusable_reason = "has no queue with graphics, compute and timestamps";
    info.usable = info.unusable_reason.empty();
    return info;
}

bool instance_has_layer(const char* name) {
    uint32_t count = 0;
    vkEnumerateInstanceLayerProperties(&count, nullptr);
    std::vector<VkLayerProperties> layers(count);
    vkEnumerateInstanceLayerProperties(&count, layers.data());
    for (const auto& l : layers)
        if (std::strcmp(l.layerName, name) == 0) return true;
    return false;
}

bool instance_has_extension(const char* name) {
    uint32_t count = 0;
    vkEnumerateInstanceExtensionProperties(nullptr, &count, nullptr);
    std::vector<VkExtensionProperties> extensions(count);
    vkEnumerateInstanceExtensionProperties(nullptr, &count, extensions.data());
    for (const auto& e : extensions)
        if (std::strcmp(e.extensionName, name) == 0) return true;
    return false;
}

Result<VkInstance> create_instance(bool validation, bool debug_utils) {
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "ConeScope";
    app.apiVersion = VK_API_VERSION_1_3;
    std::vector<const char*> layers;
    if (validation) layers.push_back(kValidationLayer);
    std::vector<const char*> extensions;
    if (debug_utils) extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);

    // With validation, synchronization validation too: a missing or wrong barrier from the pass
    // graph is then an error, not a silent race.
    VkValidationFeatureEnableEXT enables[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
    VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
    features.enabledValidationFeatureCount = 1;
    features.pEnabledValidationFeatures = enables;

    VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    if (validation) info.pNext = &features;
    info.pApplicationInfo = &app;
    info.enabledLayerCount = uint32_t(layers.size());
    info.ppEnabledLayerNames = layers.data();
    info.enabledExtensionCount = uint32_t(extensions.size());
    info.ppEnabledExtensionNames = extensions.data();
    VkInstance instance = VK_NULL_HANDLE;
    VkResult r = vkCreateInstance(&info, nullptr, &instance);
    if (r != VK_SUCCESS)
        return make_error(std::string("cannot create a Vulkan instance (") + vk_result_name(r) +
                          "): is a Vulkan driver installed? On Debian: apt-get install mesa-vulkan-drivers");
    return instance;
}

}  // namespace

// See context.h: ASan builds only.
void pin_loaded_libraries() {
#if defined(__SANITIZE_ADDRESS__)
    dl_iterate_phdr(
        [](dl_phdr_info* info, size_t, void*) {
            if (info->dlpi_name && info->dlpi_name[0] == '/')
                dlopen(info->dlpi_name, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
            return 0;
        },
        nullptr);
#endif
}

Result<std::vector<DeviceInfo>> Context::list_devices() {
    auto instance = create_instance(false, false);
    if (!instance) return instance.error();
    uint32_t count = 0;
    vkEnumeratePhysicalDevices(*instance, &count, nullptr);
    std::vector<VkPhysicalDevice> devices(count);
    vkEnumeratePhysicalDevices(*instance, &count, devices.data());
    // The driver's one-time set-up (a pthread_once inside Mesa's ICD) keeps its allocation in the
    // library; unloaded with the instance, LeakSanitizer reported it as our leak (`conescope
    // devices` under make test-sanitize). Pinned, it stays reachable, as in create().
    pin_loaded_libraries();
    std::vector<DeviceInfo> infos;
    for (uint32_t i = 0; i < count; ++i) infos.push_back(describe(i, devices[i]));
    vkDestroyInstance(*instance, nullptr);
    return infos;
}

Result<std::unique_ptr<Context>> Context::create(const ContextOptions& options) {
    std::unique_ptr<Context> ctx(new Context());
    if (options.validation && !instance_has_layer(kValidationLayer))
        return make_error(std::string("--validate: the layer ") + kValidationLayer +
                          " is not installed (Debian: apt-get install vulkan-validationlayers)");
    ctx->validation_ = options.validation;
    ctx->debug_utils_ = instance_has_extension(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    auto instance = create_instance(options.validation, ctx->debug_utils_);
    if (!instance) return instance.error();
    ctx->instance_ = *instance;

    if (ctx->debug_utils_) {
        auto create_messenger = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(ctx->instance_, "vkCreateDebugUtilsMessengerEXT"));
        ctx->begin_label_ = reinterpret_cast<PFN_vkCmdBeginDebugUtilsLabelEXT>(
            vkGetInstanceProcAddr(ctx->instance_, "vkCmdBeginDebugUtilsLabelEXT"));
        ctx->end_label_ = reinterpret_cast<PFN_vkCmdEndDebugUtilsLabelEXT>(
            vkGetInstanceProcAddr(ctx->instance_, "vkCmdEndDebugUtilsLabelEXT"));
        ctx->set_name_ = reinterpret_cast<PFN_vkSetDebugUtilsObjectNameEXT>(
            vkGetInstanceProcAddr(ctx->instance_, "vkSetDebugUtilsObjectNameEXT"));
        if (options.validation && create_messenger) {
            VkDebugUtilsMessengerCreateInfoEXT info{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
            info.messageSeverity =
                VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
            info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                               VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                               VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
            info.pfnUserCallback = &Context::debug_callback;
            info.pUserData = ctx.get();
            VK_CHECK(create_messenger(ctx->instance_, &info, nullptr, &ctx->messenger_));
        }
    }

    uint32_t count = 0;
    vkEnumeratePhysicalDevices(ctx->instance_, &count, nullptr);
    std::vector<VkPhysicalDevice> devices(count);
    vkEnumeratePhysicalDevices(ctx->instance_, &count, devices.data());
    pin_loaded_libraries();  // before any error return unloads the driver (list_devices says why)
    if (count == 0)
        return make_error("no Vulkan device found: install a GPU driver or Mesa's lavapipe "
                          "(Debian: apt-get install mesa-vulkan-drivers)");

    std::vector<DeviceInfo> infos;
    for (uint32_t i = 0; i < count; ++i) infos.push_back(describe(i, devices[i]));
    auto list = [&] {
        std::string s;
        for (const auto& d : infos)
            s += "\n  " + std::to_string(d.index) + ": " + d.name + " (" + d.type + ")" +
                 (d.usable ? "" : " - unusable: " + d.unusable_reason);
        return s;
    };

    int chosen = -1;
    if (options.device_index >= 0) {
        if (uint32_t(options.device_index) >= count)
            return make_error("--device " + std::to_string(options.device_index) + ": there are only " +
                              std::to_string(count) + " Vulkan device(s):" + list());
        if (!infos[options.device_index].usable)
            return make_error("--device " + std::to_string(options.device_index) + ": " +
                              infos[options.device_index].name + " " + infos[options.device_index].unusable_reason);
        chosen = options.device_index;
    } else {
        int best_rank = -1;
        for (uint32_t i = 0; i < count; ++i) {
            if (!infos[i].usable) continue;
            VkPhysicalDeviceProperties p;
            vkGetPhysicalDeviceProperties(devices[i], &p);
            if (device_type_rank(p.deviceType) > best_rank) {
                best_rank = device_type_rank(p.deviceType);
                chosen = int(i);
            }
        }
        if (chosen < 0) return make_error("no usable Vulkan device:" + list());
    }

    ctx->physical_ = devices[chosen];
    ctx->info_ = infos[chosen];
    vkGetPhysicalDeviceProperties(ctx->physical_, &ctx->properties_);
    vkGetPhysicalDeviceMemoryProperties(ctx->physical_, &ctx->memory_properties_);
    ctx->queue_family_ = uint32_t(find_queue_family(ctx->physical_));

    float priority = 1.0f;
    VkDeviceQueueCreateInfo queue_info{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    queue_info.queueFamilyIndex = ctx->queue_family_;
    queue_info.queueCount = 1;
    queue_info.pQueuePriorities = &priority;

    VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    f13.dynamicRendering = VK_TRUE;
    f13.synchronization2 = VK_TRUE;
    f13.maintenance4 = VK_TRUE;  // required by Vulkan 1.3; SPIR-V 1.6 compute shaders use LocalSizeId
    VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES, &f13};
    f12.hostQueryReset = VK_TRUE;
    VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f12};
    VkPhysicalDeviceFeatures supported{};
    vkGetPhysicalDeviceFeatures(ctx->physical_, &supported);
    features.features.shaderStorageImageWriteWithoutFormat = supported.shaderStorageImageWriteWithoutFormat;
    features.features.fragmentStoresAndAtomics = supported.fragmentStoresAndAtomics;
    features.features.depthClamp = supported.depthClamp;

    const char* extensions[] = {VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME};
    VkDeviceCreateInfo device_info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &features};
    device_info.queueCreateInfoCount = 1;
    device_info.pQueueCreateInfos = &queue_info;
    device_info.enabledExtensionCount = 1;
    device_info.ppEnabledExtensionNames = extensions;
    VkResult r = vkCreateDevice(ctx->physical_, &device_info, nullptr, &ctx->device_);
    if (r != VK_SUCCESS)
        return make_error("cannot create a Vulkan device on " + ctx->info_.name + " (" + vk_result_name(r) + ")");
    pin_loaded_libraries();
    vkGetDeviceQueue(ctx->device_, ctx->queue_family_, 0, &ctx->queue_);
    ctx->cmd_push_descriptor_set = reinterpret_cast<PFN_vkCmdPushDescriptorSetKHR>(
        vkGetDeviceProcAddr(ctx->device_, "vkCmdPushDescriptorSetKHR"));
    CS_CHECK(ctx->cmd_push_descriptor_set != nullptr, "vkCmdPushDescriptorSetKHR missing");

    VkCommandPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pool_info.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
    pool_info.queueFamilyIndex = ctx->queue_family_;
    VK_CHECK(vkCreateCommandPool(ctx->device_, &pool_info, nullptr, &ctx->one_time_pool_));
    return ctx;
}

Context::~Context() {
    if (device_) {
        vkDeviceWaitIdle(device_);
        if (one_time_pool_) vkDestroyCommandPool(device_, one_time_pool_, nullptr);
        vkDestroyDevice(device_, nullptr);
    }
    if (messenger_) {
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
        if (destroy) destroy(instance_, messenger_, nullptr);
    }
    if (instance_) vkDestroyInstance(instance_, nullptr);
}

VKAPI_ATTR VkBool32 VKAPI_CALL Context::debug_callback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                       VkDebugUtilsMessageTypeFlagsEXT,
                                                       const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                       void* user) {
    auto* ctx = static_cast<Context*>(user);
    const bool is_error = severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    std::fprintf(stderr, "vulkan validation %s: %s\n", is_error ? "error" : "warning",
                 data->pMessage ? data->pMessage : "");
    if (is_error) {
        std::lock_guard lock(ctx->validation_mutex_);
        ctx->validation_errors_.push_back(data->pMessage ? data->pMessage : "");
    }
    return VK_FALSE;
}

uint32_t Context::validation_error_count() const {
    std::lock_guard lock(validation_mutex_);
    return uint32_t(validation_errors_.size());
}

std::vector<std::string> Context::validation_errors() const {
    std::lock_guard lock(validation_mutex_);
    return validation_errors_;
}

uint32_t Context::find_memory_type(uint32_t type_bits, VkMemoryPropertyFlags required) const {
    for (uint32_t i = 0; i < memory_properties_.memoryTypeCount; ++i)
        if ((type_bits & (1u << i)) && (memory_properties_.memoryTypes[i].propertyFlags & required) == required)
            return i;
    fail_check("no memory type", "required property flags not available", __FILE__, __LINE__);
}

void Context::submit_and_wait(const std::function<void(VkCommandBuffer)>& record) {
    VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    alloc.commandPool = one_time_pool_;
    alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    alloc.commandBufferCount = 1;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    VK_CHECK(vkAllocateCommandBuffers(device_, &alloc, &cmd));
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VK_CHECK(vkBeginCommandBuffer(cmd, &begin));
    record(cmd);
    VK_CHECK(vkEndCommandBuffer(cmd));
    VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VkFence fence = VK_NULL_HANDLE;
    VK_CHECK(vkCreateFence(device_, &fence_info, nullptr, &fence));
    VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &cmd;
    VK_CHECK(vkQueueSubmit(queue_, 1, &submit, fence));
    VK_CHECK(vkWaitForFences(device_, 1, &fence, VK_TRUE, UINT64_MAX));
    vkDestroyFence(device_, fence, nullptr);
    vkFreeCommandBuffers(device_, one_time_pool_, 1, &cmd);
}

void Context::begin_label(VkCommandBuffer cmd, const std::string& name) const {
    if (!begin_label_) return;
    VkDebugUtilsLabelEXT label{VK_STRUCTURE_TYPE_DEBUG_UTILS_LABEL_EXT};
    label.pLabelName = name.c_str();
    begin_label_(cmd, &label);
}

void Context::end_label(VkCommandBuffer cmd) const {
    if (end_label_) end_label_(cmd);
}

void Context::set_name(VkObjectType type, uint64_t handle, const std::string& name) const {
    if (!set_name_) return;
    VkDebugUtilsObjectNameInfoEXT info{VK_STRUCTURE_TYPE_DEBUG_UTILS_OBJECT_NAME_INFO_EXT};
    info.objectType = type;
    info.objectHandle = handle;
    info.pObjectName = name.c_str();
    set_name_(device_, &info);
}

}  // namespace cs
