"""Mesa's RADV on a null device, over ctypes: one graphics pipeline per variant and ACO's statistics.

RADV_FORCE_FAMILY makes RADV create a device for that AMD family with no GPU behind it (Mesa's
shader-db setup); pipelines are compiled for it by ACO and report, through
VK_KHR_pipeline_executable_properties, per-stage statistics and (asked for) the disassembly.
Nothing is ever submitted. ctypes over libvulkan won against the PyPI `vulkan` binding and a C
helper (docs/isa.md has the measurements): no build step, no extra package, 4 ms to import.
"""

from __future__ import annotations

import ctypes as C
import ctypes.util
import glob
import os
from dataclasses import dataclass

from polarbump_gl.lab.isa import vk_structs as V

FAMILIES = ("gfx1100", "navi21", "navi10", "vega10", "polaris10")
FAMILY_NAMES = {"gfx1100": "RDNA3", "navi21": "RDNA2", "navi10": "RDNA1", "vega10": "GCN5", "polaris10": "GCN4"}
INSTALL = "apt-get install mesa-vulkan-drivers libvulkan1 glslang-tools"
RADV_ICD = "/usr/share/vulkan/icd.d/radeon_icd.*.json"


class VulkanError(RuntimeError):
    """RADV or the loader refused a step (a missing package, a family this Mesa rejects)."""


def missing() -> str | None:
    """Why the null-device compile cannot run here, as one line with what to install; None when it can."""
    if ctypes.util.find_library("vulkan") is None:
        return f"libvulkan is not installed ({INSTALL})"
    if not glob.glob(RADV_ICD):
        return f"Mesa's RADV driver is not installed ({INSTALL})"
    return None


@dataclass(frozen=True)
class Stage:
    """One shader stage of a pipeline: stage bit, SPIR-V words, and its descriptor bindings (set, binding, type)."""

    bit: int
    spirv: bytes
    bindings: tuple[tuple[int, int, int], ...]


@dataclass(frozen=True)
class VertexInput:
    """One interleaved vertex buffer: (location, components, byte offset) per attribute and the stride."""

    attributes: tuple[tuple[int, int, int], ...]
    stride: int


def _check(result: int, what: str) -> None:
    if result != 0:
        raise VulkanError(f"{what} failed (VkResult {result})")


class NullDevice:
    """A RADV device for one AMD family, without a GPU. The environment is set before the loader
    reads it: only the RADV manifest, the named family, and no shader cache (statistics are
    made by a compile, and a cache hit could skip it)."""

    def __init__(self, family: str):
        why = missing()
        if why:
            raise VulkanError(why)
        os.environ["RADV_FORCE_FAMILY"] = family
        os.environ["MESA_SHADER_CACHE_DISABLE"] = "true"
        os.environ["VK_ICD_FILENAMES"] = os.environ["VK_DRIVER_FILES"] = ":".join(sorted(glob.glob(RADV_ICD)))
        self.family = family
        self.lib = C.CDLL(ctypes.util.find_library("vulkan"))
        self._keep: list = []
        self.instance = self._instance()
        self.physical = self._physical()
        self.device = self._device()
        self._fn = {}
        self.name, self.driver_version = self._properties()

    # -- set-up ---------------------------------------------------------------------------
    def _instance(self):
        app = V.ApplicationInfo(V.APPLICATION_INFO, None, b"polarbump_gl isa", 1, b"", 0, (1 << 22) | (3 << 12))
        info = V.InstanceCreateInfo(V.INSTANCE_CREATE_INFO, None, 0, C.cast(C.pointer(app), C.c_void_p), 0, None, 0)
        handle = V.Handle()
        _check(self.lib.vkCreateInstance(C.byref(info), None, C.byref(handle)), "vkCreateInstance")
        return handle

    def _physical(self):
        count = C.c_uint32(0)
        self.lib.vkEnumeratePhysicalDevices(self.instance, C.byref(count), None)
        if count.value == 0:
            raise VulkanError(f"RADV made no device for RADV_FORCE_FAMILY={self.family} (a family this Mesa rejects?)")
        devices = (V.Handle * count.value)()
        _check(self.lib.vkEnumeratePhysicalDevices(self.instance, C.byref(count), devices), "enumerating devices")
        return V.Handle(devices[0])

    def _properties(self) -> tuple[str, str]:
        """deviceName and RADV's driverVersion (Mesa's, as VK_MAKE_VERSION) from VkPhysicalDeviceProperties."""
        raw = C.create_string_buffer(4096)  # larger than the structure (824 bytes)
        self.lib.vkGetPhysicalDeviceProperties(self.physical, raw)
        driver = int.from_bytes(raw.raw[4:8], "little")
        name = raw.raw[20:276].split(b"\0", 1)[0].decode()
        return name, f"{driver >> 22}.{(driver >> 12) & 0x3FF}.{driver & 0xFFF}"

    def _device(self):
        exe = V.BoolFeature(V.EXECUTABLE_FEATURES, None, 1)  # pipelineExecutableInfo
        dyn = V.BoolFeature(V.DYNAMIC_RENDERING_FEATURES, C.cast(C.pointer(exe), C.c_void_p), 1)
        names = (C.c_char_p * 2)(b"VK_KHR_pipeline_executable_properties", b"VK_KHR_dynamic_rendering")
        prio = C.c_float(1.0)
        queue = V.DeviceQueueCreateInfo(V.DEVICE_QUEUE_CREATE_INFO, None, 0, 0, 1, C.pointer(prio))
        info = V.DeviceCreateInfo(
            V.DEVICE_CREATE_INFO, C.cast(C.pointer(dyn), C.c_void_p), 0, 1,
            C.cast(C.pointer(queue), C.c_void_p), 0, None, 2, C.cast(names, C.c_void_p), None,
        )  # fmt: skip
        handle = V.Handle()
        _check(self.lib.vkCreateDevice(self.physical, C.byref(info), None, C.byref(handle)), "vkCreateDevice")
        return handle

    def _proc(self, name: str):
        if name not in self._fn:
            get = self.lib.vkGetDeviceProcAddr
            get.restype = C.c_void_p
            addr = get(self.device, name.encode())
            if not addr:
                raise VulkanError(f"{name} is not exposed by RADV for {self.family}")
            self._fn[name] = C.CFUNCTYPE(C.c_int32, V.Handle, C.c_void_p, C.POINTER(C.c_uint32), C.c_void_p)(addr)
        return self._fn[name]

    def close(self) -> None:
        self.lib.vkDestroyDevice(self.device, None)
        self.lib.vkDestroyInstance(self.instance, None)

    # -- one pipeline -----------------------------------------------------------------------
    def _module(self, words: bytes):
        info = V.ShaderModuleCreateInfo(
            V.SHADER_MODULE_CREATE_INFO, None, 0, len(words), C.cast(C.c_char_p(words), C.c_void_p)
        )
        handle = V.Handle()
        _check(self.lib.vkCreateShaderModule(self.device, C.byref(info), None, C.byref(handle)), "vkCreateShaderModule")
        return handle

    def _layout(self, stages: list[Stage]):
        merged: dict[tuple[int, int], list[int]] = {}  # (set, binding) -> [type, stage bits]
        for st in stages:
            for s, b, t in st.bindings:
                merged.setdefault((s, b), [t, 0])[1] |= st.bit
        sets = []
        for s in range(max((k[0] for k in merged), default=-1) + 1):
            rows = [(b, t, bits) for (ss, b), (t, bits) in sorted(merged.items()) if ss == s]
            arr = (V.DescriptorSetLayoutBinding * max(1, len(rows)))(
                *[V.DescriptorSetLayoutBinding(b, t, 1, bits, None) for b, t, bits in rows]
            )
            info = V.DescriptorSetLayoutCreateInfo(
                V.DESCRIPTOR_SET_LAYOUT_CREATE_INFO, None, 0, len(rows), C.cast(arr, C.c_void_p)
            )
            handle = V.Handle()
            _check(
                self.lib.vkCreateDescriptorSetLayout(self.device, C.byref(info), None, C.byref(handle)), "a set layout"
            )
            sets.append(handle)
        arr = (V.Handle * max(1, len(sets)))(*sets)
        info = V.PipelineLayoutCreateInfo(
            V.PIPELINE_LAYOUT_CREATE_INFO, None, 0, len(sets), C.cast(arr, C.c_void_p), 0, None
        )
        layout = V.Handle()
        _check(
            self.lib.vkCreatePipelineLayout(self.device, C.byref(info), None, C.byref(layout)), "vkCreatePipelineLayout"
        )
        return layout, sets

    def pipeline(self, stages: list[Stage], vertex: VertexInput, color_targets: int, isa: bool = False) -> dict:
        """Compile one graphics pipeline and return {stage bit: {"stats": {name: value}, "isa": text}}.

        The fixed state is the GL renderer's: triangles, no culling, depth test on a D32 target,
        RGBA32F colour targets without blending, one sample; viewport and scissor are dynamic."""
        modules = [self._module(st.spirv) for st in stages]
        layout, sets = self._layout(stages)
        main = C.c_char_p(b"main")
        infos = (V.ShaderStageCreateInfo * len(stages))(
            *[
                V.ShaderStageCreateInfo(V.PIPELINE_SHADER_STAGE_CREATE_INFO, None, 0, st.bit, m, main, None)
                for st, m in zip(stages, modules)
            ]
        )
        binding = V.VertexBinding(0, vertex.stride, 0)
        attrs = (V.VertexAttribute * len(vertex.attributes))(
            *[V.VertexAttribute(loc, 0, V.FORMAT[n], off) for loc, n, off in vertex.attributes]
        )
        keep = [infos, binding, attrs, main]
        vin = V.VertexInputState(V.VERTEX_INPUT_STATE, None, 0, 1, C.addressof(binding), len(attrs), C.addressof(attrs))
        ia = V.InputAssemblyState(V.INPUT_ASSEMBLY_STATE, None, 0, 3, 0)  # TRIANGLE_LIST
        vp = V.ViewportState(V.VIEWPORT_STATE, None, 0, 1, None, 1, None)
        rs = V.RasterizationState(V.RASTERIZATION_STATE, None, 0, 0, 0, 0, 0, 1, 0, 0.0, 0.0, 0.0, 1.0)  # CCW front
        ms = V.MultisampleState(V.MULTISAMPLE_STATE, None, 0, 1, 0, 0.0, None, 0, 0)
        ds = V.DepthStencilState(V.DEPTH_STENCIL_STATE, None, 0, 1, 1, 1)  # LESS, as GL's default
        blend = (V.ColorBlendAttachment * color_targets)(
            *[V.ColorBlendAttachment(0, 0, 0, 0, 0, 0, 0, 0xF)] * color_targets
        )
        cb = V.ColorBlendState(V.COLOR_BLEND_STATE, None, 0, 0, 0, color_targets, C.addressof(blend))
        dyn_states = (C.c_uint32 * 2)(V.DYNAMIC_VIEWPORT, V.DYNAMIC_SCISSOR)
        dyn = V.DynamicState(V.DYNAMIC_STATE, None, 0, 2, C.addressof(dyn_states))
        formats = (C.c_uint32 * color_targets)(*[V.FORMAT[4]] * color_targets)
        rendering = V.RenderingCreateInfo(
            V.PIPELINE_RENDERING_CREATE_INFO, None, 0, color_targets, C.addressof(formats), V.D32_SFLOAT, 0
        )
        keep += [vin, ia, vp, rs, ms, ds, blend, cb, dyn_states, dyn, formats, rendering]
        flags = V.CAPTURE_STATISTICS | (V.CAPTURE_INTERNAL_REPRESENTATIONS if isa else 0)
        info = V.GraphicsPipelineCreateInfo(
            V.GRAPHICS_PIPELINE_CREATE_INFO, C.addressof(rendering), flags, len(stages), C.addressof(infos),
            C.addressof(vin), C.addressof(ia), None, C.addressof(vp), C.addressof(rs), C.addressof(ms),
            C.addressof(ds), C.addressof(cb), C.addressof(dyn), layout, None, 0, None, -1,
        )  # fmt: skip
        pipe = V.Handle()
        try:
            _check(
                self.lib.vkCreateGraphicsPipelines(self.device, None, 1, C.byref(info), None, C.byref(pipe)),
                "vkCreateGraphicsPipelines",
            )
            return self._executables(pipe, isa)
        finally:
            if pipe.value:
                self.lib.vkDestroyPipeline(self.device, pipe, None)
            self.lib.vkDestroyPipelineLayout(self.device, layout, None)
            for s in sets:
                self.lib.vkDestroyDescriptorSetLayout(self.device, s, None)
            for m in modules:
                self.lib.vkDestroyShaderModule(self.device, m, None)

    def _executables(self, pipe, isa: bool) -> dict:
        pinfo = V.PipelineInfo(V.PIPELINE_INFO, None, pipe)
        props = _query(
            self._proc("vkGetPipelineExecutablePropertiesKHR"),
            self.device,
            pinfo,
            V.ExecutableProperties,
            V.EXECUTABLE_PROPERTIES,
        )
        out = {}
        for i, p in enumerate(props):
            einfo = V.ExecutableInfo(V.EXECUTABLE_INFO, None, pipe, i)
            stats = _query(
                self._proc("vkGetPipelineExecutableStatisticsKHR"),
                self.device,
                einfo,
                V.ExecutableStatistic,
                V.EXECUTABLE_STATISTIC,
            )
            entry = {
                "name": p.name.decode(),
                "subgroup_size": p.subgroupSize,
                "stats": {s.name.decode(): _value(s) for s in stats},
            }
            if isa:
                entry["isa"] = self._representations(einfo)
            out.setdefault(p.stages, entry)  # a merged stage is reported once, under its first bit
        return out

    def _representations(self, einfo) -> dict[str, str]:
        fn = self._proc("vkGetPipelineExecutableInternalRepresentationsKHR")
        reps = _query(fn, self.device, einfo, V.InternalRepresentation, V.EXECUTABLE_INTERNAL_REPRESENTATION)
        bufs = [C.create_string_buffer(r.dataSize) for r in reps]
        for r, b in zip(reps, bufs):
            r.pData = C.cast(b, C.c_void_p)
        count = C.c_uint32(len(reps))
        _check(fn(self.device, C.byref(einfo), C.byref(count), reps), "reading the internal representations")
        return {r.name.decode(): b.raw[: r.dataSize].rstrip(b"\0").decode(errors="replace") for r, b in zip(reps, bufs)}


def _query(fn, device, info, kind, stype) -> C.Array:
    """Vulkan's two-call pattern: the count, then that many structures with sType set."""
    count = C.c_uint32(0)
    _check(fn(device, C.byref(info), C.byref(count), None), f"counting {kind.__name__}")
    arr = (kind * count.value)()
    for a in arr:
        a.sType = stype
    _check(fn(device, C.byref(info), C.byref(count), arr), f"reading {kind.__name__}")
    return arr


def _value(stat) -> int | float:
    f = stat.format
    return (
        stat.value.f64
        if f == V.STAT_FLOAT64
        else stat.value.i64
        if f == V.STAT_INT64
        else stat.value.u64
        if f == V.STAT_UINT64
        else bool(stat.value.b32)
    )
