"""The Vulkan structures and constants the null-device compile needs, as ctypes (vulkan_core.h, 64-bit).

Only what vulkan.py uses: an instance, a device with pipelineExecutableInfo and dynamicRendering,
shader modules, a descriptor/pipeline layout, one graphics pipeline and the
VK_KHR_pipeline_executable_properties queries.
"""

from __future__ import annotations

import ctypes as C

u32, u64, f32, vp, cp, sz = C.c_uint32, C.c_uint64, C.c_float, C.c_void_p, C.c_char_p, C.c_size_t
Handle = C.c_void_p  # dispatchable and (on 64-bit) non-dispatchable handles alike

# VkStructureType
APPLICATION_INFO, INSTANCE_CREATE_INFO, DEVICE_QUEUE_CREATE_INFO, DEVICE_CREATE_INFO = 0, 1, 2, 3
SHADER_MODULE_CREATE_INFO, PIPELINE_SHADER_STAGE_CREATE_INFO = 16, 18
VERTEX_INPUT_STATE, INPUT_ASSEMBLY_STATE, VIEWPORT_STATE, RASTERIZATION_STATE = 19, 20, 22, 23
MULTISAMPLE_STATE, DEPTH_STENCIL_STATE, COLOR_BLEND_STATE, DYNAMIC_STATE = 24, 25, 26, 27
GRAPHICS_PIPELINE_CREATE_INFO, PIPELINE_LAYOUT_CREATE_INFO, DESCRIPTOR_SET_LAYOUT_CREATE_INFO = 28, 30, 32
PIPELINE_RENDERING_CREATE_INFO, DYNAMIC_RENDERING_FEATURES = 1000044002, 1000044003
EXECUTABLE_FEATURES, PIPELINE_INFO, EXECUTABLE_PROPERTIES = 1000269000, 1000269001, 1000269002
EXECUTABLE_INFO, EXECUTABLE_STATISTIC, EXECUTABLE_INTERNAL_REPRESENTATION = 1000269003, 1000269004, 1000269005

STAGE_VERTEX, STAGE_FRAGMENT = 0x1, 0x10
CAPTURE_STATISTICS, CAPTURE_INTERNAL_REPRESENTATIONS = 0x40, 0x80  # VkPipelineCreateFlagBits
UNIFORM_BUFFER, COMBINED_IMAGE_SAMPLER = 6, 1  # VkDescriptorType
FORMAT = {1: 100, 2: 103, 3: 106, 4: 109}  # R32..R32G32B32A32_SFLOAT by component count
D32_SFLOAT = 126
DYNAMIC_VIEWPORT, DYNAMIC_SCISSOR = 0, 1
STAT_BOOL32, STAT_INT64, STAT_UINT64, STAT_FLOAT64 = 0, 1, 2, 3


def struct(name: str, fields: list[tuple[str, object]]) -> type:
    return type(name, (C.Structure,), {"_fields_": fields})


S = [("sType", u32), ("pNext", vp)]  # every extensible structure starts so
ApplicationInfo = struct(
    "ApplicationInfo", S + [("pApplicationName", cp), ("applicationVersion", u32), ("pEngineName", cp),
                            ("engineVersion", u32), ("apiVersion", u32)]
)  # fmt: skip
InstanceCreateInfo = struct(
    "InstanceCreateInfo", S + [("flags", u32), ("pApplicationInfo", vp), ("enabledLayerCount", u32),
                               ("ppEnabledLayerNames", vp), ("enabledExtensionCount", u32),
                               ("ppEnabledExtensionNames", vp)]
)  # fmt: skip
DeviceQueueCreateInfo = struct(
    "DeviceQueueCreateInfo", S + [("flags", u32), ("queueFamilyIndex", u32), ("queueCount", u32),
                                  ("pQueuePriorities", C.POINTER(f32))]
)  # fmt: skip
DeviceCreateInfo = struct(
    "DeviceCreateInfo", S + [("flags", u32), ("queueCreateInfoCount", u32), ("pQueueCreateInfos", vp),
                             ("enabledLayerCount", u32), ("ppEnabledLayerNames", vp),
                             ("enabledExtensionCount", u32), ("ppEnabledExtensionNames", vp),
                             ("pEnabledFeatures", vp)]
)  # fmt: skip
BoolFeature = struct("BoolFeature", S + [("enabled", u32)])  # any feature struct of one VkBool32
ShaderModuleCreateInfo = struct(
    "ShaderModuleCreateInfo", S + [("flags", u32), ("codeSize", sz), ("pCode", vp)]
)  # fmt: skip
DescriptorSetLayoutBinding = struct(
    "DescriptorSetLayoutBinding", [("binding", u32), ("descriptorType", u32), ("descriptorCount", u32),
                                   ("stageFlags", u32), ("pImmutableSamplers", vp)]
)  # fmt: skip
DescriptorSetLayoutCreateInfo = struct(
    "DescriptorSetLayoutCreateInfo", S + [("flags", u32), ("bindingCount", u32), ("pBindings", vp)]
)  # fmt: skip
PipelineLayoutCreateInfo = struct(
    "PipelineLayoutCreateInfo", S + [("flags", u32), ("setLayoutCount", u32), ("pSetLayouts", vp),
                                     ("pushConstantRangeCount", u32), ("pPushConstantRanges", vp)]
)  # fmt: skip
ShaderStageCreateInfo = struct(
    "ShaderStageCreateInfo", S + [("flags", u32), ("stage", u32), ("module", Handle), ("pName", cp),
                                  ("pSpecializationInfo", vp)]
)  # fmt: skip
VertexBinding = struct("VertexBinding", [("binding", u32), ("stride", u32), ("inputRate", u32)])
VertexAttribute = struct("VertexAttribute", [("location", u32), ("binding", u32), ("format", u32), ("offset", u32)])
VertexInputState = struct(
    "VertexInputState", S + [("flags", u32), ("bindingCount", u32), ("pBindings", vp),
                             ("attributeCount", u32), ("pAttributes", vp)]
)  # fmt: skip
InputAssemblyState = struct("InputAssemblyState", S + [("flags", u32), ("topology", u32), ("restart", u32)])
ViewportState = struct(
    "ViewportState", S + [("flags", u32), ("viewportCount", u32), ("pViewports", vp), ("scissorCount", u32),
                          ("pScissors", vp)]
)  # fmt: skip
RasterizationState = struct(
    "RasterizationState", S + [("flags", u32), ("depthClamp", u32), ("discard", u32), ("polygonMode", u32),
                               ("cullMode", u32), ("frontFace", u32), ("depthBias", u32), ("biasConstant", f32),
                               ("biasClamp", f32), ("biasSlope", f32), ("lineWidth", f32)]
)  # fmt: skip
MultisampleState = struct(
    "MultisampleState", S + [("flags", u32), ("samples", u32), ("sampleShading", u32), ("minSampleShading", f32),
                             ("pSampleMask", vp), ("alphaToCoverage", u32), ("alphaToOne", u32)]
)  # fmt: skip
StencilOpState = struct(
    "StencilOpState", [(n, u32) for n in ("fail", "pass_", "depthFail", "compare", "cm", "wm", "ref")]
)
DepthStencilState = struct(
    "DepthStencilState", S + [("flags", u32), ("depthTest", u32), ("depthWrite", u32), ("compareOp", u32),
                              ("boundsTest", u32), ("stencilTest", u32), ("front", StencilOpState),
                              ("back", StencilOpState), ("minBounds", f32), ("maxBounds", f32)]
)  # fmt: skip
ColorBlendAttachment = struct(
    "ColorBlendAttachment", [(n, u32) for n in ("blend", "a", "b", "c", "d", "e", "f", "mask")]
)
ColorBlendState = struct(
    "ColorBlendState", S + [("flags", u32), ("logicOpEnable", u32), ("logicOp", u32), ("attachmentCount", u32),
                            ("pAttachments", vp), ("constants", f32 * 4)]
)  # fmt: skip
DynamicState = struct("DynamicState", S + [("flags", u32), ("count", u32), ("pStates", vp)])
RenderingCreateInfo = struct(
    "RenderingCreateInfo", S + [("viewMask", u32), ("colorCount", u32), ("pColorFormats", vp),
                                ("depthFormat", u32), ("stencilFormat", u32)]
)  # fmt: skip
GraphicsPipelineCreateInfo = struct(
    "GraphicsPipelineCreateInfo", S + [("flags", u32), ("stageCount", u32), ("pStages", vp),
                                       ("pVertexInputState", vp), ("pInputAssemblyState", vp),
                                       ("pTessellationState", vp), ("pViewportState", vp),
                                       ("pRasterizationState", vp), ("pMultisampleState", vp),
                                       ("pDepthStencilState", vp), ("pColorBlendState", vp),
                                       ("pDynamicState", vp), ("layout", Handle), ("renderPass", Handle),
                                       ("subpass", u32), ("basePipeline", Handle), ("basePipelineIndex", C.c_int32)]
)  # fmt: skip
PipelineInfo = struct("PipelineInfo", S + [("pipeline", Handle)])
ExecutableProperties = struct(
    "ExecutableProperties", S + [("stages", u32), ("name", C.c_char * 256), ("description", C.c_char * 256),
                                 ("subgroupSize", u32)]
)  # fmt: skip
ExecutableInfo = struct("ExecutableInfo", S + [("pipeline", Handle), ("executableIndex", u32)])
StatValue = type(
    "StatValue", (C.Union,), {"_fields_": [("b32", u32), ("i64", C.c_int64), ("u64", u64), ("f64", C.c_double)]}
)
ExecutableStatistic = struct(
    "ExecutableStatistic", S + [("name", C.c_char * 256), ("description", C.c_char * 256), ("format", u32),
                                ("value", StatValue)]
)  # fmt: skip
InternalRepresentation = struct(
    "InternalRepresentation", S + [("name", C.c_char * 256), ("description", C.c_char * 256), ("isText", u32),
                                   ("dataSize", sz), ("pData", vp)]
)  # fmt: skip
