#!/usr/bin/env python3
"""Writes the broken-file corpus (and valid_features.gltf) used by tests/corpus.rs.

Run from this directory: python3 generate.py. Files are small and committed; this script
documents how each was made — except valid_meshopt_compression.gltf, whose compressed streams
come from meshoptimizer's encoders: it is the file tests/meshopt.rs builds (`gltf(encoded())`).
"""
import base64, json, struct, zlib, copy

def uri(b):
    return "data:application/octet-stream;base64," + base64.b64encode(b).decode()

POS = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
IDX = struct.pack("<3H", 0, 1, 2) + b"\0\0"
DATA = POS + IDX  # 44 bytes

def base():
    return {
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "buffers": [{"byteLength": len(DATA), "uri": uri(DATA)}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 36},
            {"buffer": 0, "byteOffset": 36, "byteLength": 6},
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
             "min": [0, 0, 0], "max": [1, 1, 0]},
            {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"},
        ],
    }

def write(name, doc):
    with open(name, "w") as f:
        json.dump(doc, f, indent=1)

def glb(doc, bin_bytes, version=2):
    j = json.dumps(doc).encode()
    j += b" " * ((4 - len(j) % 4) % 4)
    out = struct.pack("<I4s", len(j), b"JSON") + j
    if bin_bytes is not None:
        b = bin_bytes + b"\0" * ((4 - len(bin_bytes) % 4) % 4)
        out += struct.pack("<I4s", len(b), b"BIN\0") + b
    return b"glTF" + struct.pack("<II", version, 12 + len(out)) + out

def png(w, h, rgba=None):
    def chunk(t, d):
        return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
    ihdr = struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0)
    if rgba is None:
        idat = b""
    else:
        raw = b"".join(b"\0" + rgba[y * w * 4:(y + 1) * w * 4] for y in range(h))
        idat = zlib.compress(raw)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", idat) + chunk(b"IEND", b"")

def glb_doc():
    d = base()
    d["buffers"] = [{"byteLength": len(DATA)}]
    return d

# --- container / JSON level -------------------------------------------------------------
open("empty.gltf", "wb").close()
good_glb = glb(glb_doc(), DATA)
open("truncated_header.glb", "wb").write(good_glb[:10])
open("truncated_body.glb", "wb").write(good_glb[:60])
open("truncated_bin_chunk.glb", "wb").write(
    good_glb[:-8] + b"\0" * 0 if False else (lambda g: g[:8] + struct.pack("<I", len(g) - 8) + g[12:-8])(good_glb))
open("bad_magic.glb", "wb").write(b"glTX" + good_glb[4:])
open("version1.glb", "wb").write(glb(glb_doc(), DATA, version=1))
open("glb_missing_bin.glb", "wb").write(glb(glb_doc(), None))
with open("invalid_json.gltf", "w") as f:
    f.write('{"asset": {"version": "2.0"}, "meshes": [')
with open("wrong_json_type.gltf", "w") as f:
    f.write('{"asset": {"version": "2.0"}, "meshes": 5}')
# Deeply nested unknown JSON must not overflow the stack (it is skipped; the file loads).
with open("valid_deep_nesting.gltf", "w") as f:
    deep = "[" * 100000 + "]" * 100000
    f.write('{"asset": {"version": "2.0", "extensions": {"x": ' + deep + '}}, "extras": ' + deep + '}')

# --- validation ---------------------------------------------------------------------------
d = base(); d["meshes"][0]["primitives"][0]["indices"] = 7; write("dangling_indices.gltf", d)
d = base(); d["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 9; write("dangling_position.gltf", d)
d = base(); d["extensionsUsed"] = ["KHR_draco_mesh_compression"]
d["extensionsRequired"] = ["KHR_draco_mesh_compression"]; write("required_extension.gltf", d)

# --- buffers and accessors ----------------------------------------------------------------
d = base(); d["accessors"][0]["count"] = 10; write("accessor_overrun.gltf", d)
d = base(); d["accessors"][0]["count"] = 2 ** 40; write("huge_accessor.gltf", d)
d = base(); d["bufferViews"][0]["byteLength"] = 1000; write("view_overrun.gltf", d)
d = base(); del d["accessors"][0]["bufferView"]; d["accessors"][0]["count"] = 50_000_000
d["accessors"][0]["sparse"] = {"count": 1, "indices": {"bufferView": 1, "componentType": 5123},
                               "values": {"bufferView": 0}}
write("huge_viewless_accessor.gltf", d)  # sparse-only: 600 MB of claimed zeros
d = base(); d["buffers"][0]["byteLength"] = 100; write("buffer_too_short.gltf", d)
d = base(); d["buffers"][0]["uri"] = "does_not_exist.bin"; write("missing_buffer_file.gltf", d)
d = base(); d["buffers"][0]["uri"] = "data:application/octet-stream;base64,@@@@"; write("bad_base64.gltf", d)
d = base(); d["bufferViews"][0]["byteStride"] = 4; write("stride_too_small.gltf", d)
d = base(); d["accessors"][1]["componentType"] = 5126; d["bufferViews"][1]["byteLength"] = 6
write("float_indices.gltf", d)
d = base(); d["accessors"][0]["type"] = "VEC2"; write("position_vec2.gltf", d)
d = base()
d["accessors"][0]["sparse"] = {"count": 1,
    "indices": {"bufferView": 1, "componentType": 5123},
    "values": {"bufferView": 0}}
bad = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0) + struct.pack("<3H", 9, 0, 0) + b"\0\0"
d["buffers"][0] = {"byteLength": len(bad), "uri": uri(bad)}
write("sparse_index_out_of_range.gltf", d)

# --- geometry -----------------------------------------------------------------------------
bad = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0) + struct.pack("<3H", 0, 1, 5) + b"\0\0"
d = base(); d["buffers"][0] = {"byteLength": len(bad), "uri": uri(bad)}; write("index_out_of_range.gltf", d)
for name, v in (("nan_position.gltf", float("nan")), ("inf_position.gltf", float("inf"))):
    bad = struct.pack("<9f", 0, 0, 0, 1, v, 0, 0, 1, 0) + IDX
    d = base(); d["buffers"][0] = {"byteLength": len(bad), "uri": uri(bad)}; write(name, d)
d = base()
d["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = 2
d["accessors"].append({"bufferView": 0, "componentType": 5126, "count": 2, "type": "VEC3"})
write("attribute_count_mismatch.gltf", d)

# --- hierarchy ----------------------------------------------------------------------------
d = base(); d["nodes"] = [{"mesh": 0, "children": [1]}, {"children": [2]}, {"children": [1]}]
write("node_cycle.gltf", d)
d = base(); d["nodes"] = [{"mesh": 0, "children": [0]}]; write("node_self_child.gltf", d)
d = base(); d["nodes"] = [{"children": [2]}, {"children": [2]}, {"mesh": 0}]; d["scenes"] = [{"nodes": [0, 1]}]
write("node_two_parents.gltf", d)

# --- images and materials -----------------------------------------------------------------
def textured(image):
    d = base()
    d["images"] = [image]
    d["textures"] = [{"source": 0}]
    d["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]
    d["meshes"][0]["primitives"][0]["material"] = 0
    return d
write("missing_image.gltf", textured({"uri": "nope.png"}))
write("undecodable_image.gltf", textured({"uri": "data:image/png;base64," + base64.b64encode(b"\x89PNG\r\n\x1a\nnot really").decode()}))
write("huge_image.gltf", textured({"uri": "data:image/png;base64," + base64.b64encode(png(100000, 100000)).decode()}))
write("not_an_image.gltf", textured({"uri": "data:image/png;base64," + base64.b64encode(b"GIF89a....").decode()}))
d = base(); d["materials"] = [{"extras": {"ashlight": {"phong": {"shininess": "shiny"}}}}]
d["meshes"][0]["primitives"][0]["material"] = 0; write("override_wrong_type.gltf", d)
d = base(); d["materials"] = [{"extras": {"ashlight": {"cook_torrance": {"ior": 1.5, "f0": 0.04}}}}]
d["meshes"][0]["primitives"][0]["material"] = 0; write("override_ior_and_f0.gltf", d)
d = base(); d["materials"] = [{"extras": {"ashlight": {"phong": {"glossiness": 3}}}}]
d["meshes"][0]["primitives"][0]["material"] = 0; write("override_unknown_key.gltf", d)

# --- a valid file exercising many features -------------------------------------------------
# interleaved (strided) position+uv buffer, quantized normalized-short normals, sparse
# position override, u8 indices, TRS and matrix nodes, cameras, lights, texture transform,
# unlit, emissive strength, a valid extras override, and an unknown optional extension.
inter = b""
pos = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0)]
uvs = [(0, 0), (65535, 0), (0, 65535), (65535, 65535)]
for p, t in zip(pos, uvs):
    inter += struct.pack("<3f2H", *p, *t) + b"\0" * 8  # stride 24
nrm = struct.pack("<4h4h4h4h", 0, 0, 32767, 0, 0, 0, 32767, 0, 0, 0, 32767, 0, 0, 0, 32767, 0)
idx = bytes([0, 1, 2, 2, 1, 3]) + b"\0\0"
sp_idx = struct.pack("<H", 3) + b"\0\0"
sp_val = struct.pack("<3f", 2, 2, 0)
pix = bytes([255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255])
img = png(2, 2, pix)
blob = inter + nrm + idx + sp_idx + sp_val
o_nrm = len(inter); o_idx = o_nrm + len(nrm); o_spi = o_idx + len(idx); o_spv = o_spi + len(sp_idx)
doc = {
    "asset": {"version": "2.0"},
    "extensionsUsed": ["KHR_lights_punctual", "KHR_texture_transform", "KHR_materials_unlit",
                        "KHR_materials_emissive_strength", "KHR_mesh_quantization", "EXT_ashlight_unknown"],
    "extensionsRequired": ["KHR_mesh_quantization"],
    "scene": 1,
    "scenes": [{"nodes": [3]}, {"nodes": [0]}],
    "nodes": [
        {"translation": [1, 2, 3], "children": [1, 2]},
        {"mesh": 0, "matrix": [2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 0, 0, 10, 1]},
        {"camera": 0, "extensions": {"KHR_lights_punctual": {"light": 2}}, "children": [4]},
        {"camera": 1},
        {"extensions": {"KHR_lights_punctual": {"light": 0}}},
    ],
    "cameras": [
        {"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1, "zfar": 100, "aspectRatio": 1.5}},
        {"type": "orthographic", "orthographic": {"xmag": 2, "ymag": 1, "znear": 0.01, "zfar": 50}},
    ],
    "extensions": {"KHR_lights_punctual": {"lights": [
        {"type": "directional", "color": [1, 0.9, 0.8], "intensity": 3},
        {"type": "point", "intensity": 20, "range": 5},
        {"type": "spot", "intensity": 50, "spot": {"innerConeAngle": 0.1, "outerConeAngle": 0.5}},
    ]}},
    "meshes": [{"primitives": [{
        "attributes": {"POSITION": 0, "TEXCOORD_0": 1, "NORMAL": 2},
        "indices": 3, "material": 0}]}],
    "materials": [{
        "name": "featured",
        "pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.25, 1, 1], "metallicFactor": 0.0,
            "roughnessFactor": 0.5,
            "baseColorTexture": {"index": 0, "texCoord": 0, "extensions": {"KHR_texture_transform":
                {"offset": [0.5, 0], "rotation": 0.25, "scale": [2, 2]}}}},
        "normalTexture": {"index": 1, "scale": 0.5, "extensions": {"KHR_texture_transform": {"scale": [3, 3]}}},
        "emissiveFactor": [1, 0.5, 0],
        "emissiveTexture": {"index": 0},
        "alphaMode": "MASK", "alphaCutoff": 0.25, "doubleSided": True,
        "extensions": {"KHR_materials_unlit": {}, "KHR_materials_emissive_strength": {"emissiveStrength": 4}},
        "extras": {"ashlight": {"phong": {"shininess": 32, "diffuse": [0.1, 0.2, 0.3]},
                                 "cook_torrance": {"m": 0.3, "ior": 1.5}}, "other": 1},
    }],
    "samplers": [{"magFilter": 9728, "minFilter": 9984, "wrapS": 33071, "wrapT": 33648}],
    "images": [{"uri": "data:image/png;base64," + base64.b64encode(img).decode()}],
    "textures": [{"source": 0, "sampler": 0}, {"source": 0}],
    "buffers": [{"byteLength": len(blob), "uri": uri(blob)}],
    "bufferViews": [
        {"buffer": 0, "byteOffset": 0, "byteLength": len(inter), "byteStride": 24},
        {"buffer": 0, "byteOffset": o_nrm, "byteLength": len(nrm), "byteStride": 8},
        {"buffer": 0, "byteOffset": o_idx, "byteLength": 6},
        {"buffer": 0, "byteOffset": o_spi, "byteLength": 2},
        {"buffer": 0, "byteOffset": o_spv, "byteLength": 12},
    ],
    "accessors": [
        {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0, 0, 0], "max": [2, 2, 0],
         "sparse": {"count": 1, "indices": {"bufferView": 3, "componentType": 5123}, "values": {"bufferView": 4}}},
        {"bufferView": 0, "byteOffset": 12, "componentType": 5123, "normalized": True, "count": 4, "type": "VEC2"},
        {"bufferView": 1, "componentType": 5122, "normalized": True, "count": 4, "type": "VEC3"},
        {"bufferView": 2, "componentType": 5121, "count": 6, "type": "SCALAR"},
    ],
}
write("valid_features.gltf", doc)

# --- valid files the glTF 2.0 specification allows and a stricter importer refuses ---------
# (tests/corpus.rs loads each; the CLI's tests/conformance.rs renders each with exit 0)
d = base()
d["accessors"].append({"componentType": 5126, "count": 3, "type": "VEC3"})  # zeros
d["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = 2
d["accessors"][2]["type"] = "VEC2"
write("valid_viewless_accessor.gltf", d)
d = textured({"uri": "data:image/png;base64," + base64.b64encode(png(1, 1, bytes([200, 100, 50, 255]))).decode()})
d["textures"] = [{"extensions": {"KHR_texture_basisu": {"source": 0}}}]
d["extensionsUsed"] = ["KHR_texture_basisu"]
write("valid_sourceless_texture.gltf", d)
d = base()
with open("valid_integral_floats.gltf", "w") as f:
    f.write(json.dumps(d, indent=1).replace('"count": 3', '"count": 3.0').replace('"nodes": [\n    0', '"nodes": [\n    0.0'))
d = base()
d["buffers"][0]["uri"] = "data:application/octet-stream," + "".join("%%%02X" % b for b in DATA)
write("valid_percent_data_uri.gltf", d)
write("valid_no_meshes.gltf", {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"name": "empty"}]})
d = base()
d["meshes"][0]["primitives"][0]["mode"] = 0  # points
del d["meshes"][0]["primitives"][0]["indices"]
write("valid_points_only.gltf", d)

def lines_and_points():
    """A grey quad framed by a red line loop, crossed by a green line strip, with a 3x3 grid
    of blue points in front: modes 4, 2, 3 and 0 (the render suite has a golden of it)."""
    blocks = [
        [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)],
        [(-0.1, -0.1, 0.01), (1.1, -0.1, 0.01), (1.1, 1.1, 0.01), (-0.1, 1.1, 0.01)],
        [(0, 0, 0.02), (0.5, 0.8, 0.02), (1, 0, 0.02)],
        [(x / 4, y / 4, 0.03) for x in (1, 2, 3) for y in (1, 2, 3)],
    ]
    data, views, accessors = b"", [], []
    for pts in blocks:
        block = b"".join(struct.pack("<3f", *p) for p in pts)
        views.append({"buffer": 0, "byteOffset": len(data), "byteLength": len(block)})
        accessors.append({"bufferView": len(views) - 1, "componentType": 5126,
                          "count": len(pts), "type": "VEC3",
                          "min": [min(p[i] for p in pts) for i in range(3)],
                          "max": [max(p[i] for p in pts) for i in range(3)]})
        data += block
    quad = struct.pack("<6H", 0, 1, 2, 0, 2, 3)
    views.append({"buffer": 0, "byteOffset": len(data), "byteLength": len(quad)})
    accessors.append({"bufferView": len(views) - 1, "componentType": 5123, "count": 6,
                      "type": "SCALAR"})
    data += quad
    colours = [(0.5, 0.5, 0.5, 1), (1, 0, 0, 1), (0, 1, 0, 1), (0, 0, 1, 1)]
    modes = [4, 2, 3, 0]
    prims = [{"attributes": {"POSITION": i}, "mode": modes[i], "material": i} for i in range(4)]
    prims[0]["indices"] = 4
    return {
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "materials": [{"pbrMetallicRoughness": {"baseColorFactor": list(c), "metallicFactor": 0}}
                      for c in colours],
        "meshes": [{"primitives": prims}],
        "buffers": [{"byteLength": len(data), "uri": uri(data)}],
        "bufferViews": views,
        "accessors": accessors,
    }
write("valid_lines_and_points.gltf", lines_and_points())
# KHR_materials_pbrSpecularGlossiness with a diffuse and a specularGlossiness texture (2x2):
# converted texel by texel on import. The triangle needs texture coordinates to sample them.
d = base()
UV = struct.pack("<6f", 0, 0, 1, 0, 0, 1)
d["buffers"][0] = {"byteLength": len(DATA + UV), "uri": uri(DATA + UV)}
d["bufferViews"].append({"buffer": 0, "byteOffset": len(DATA), "byteLength": len(UV)})
d["accessors"].append({"bufferView": 2, "componentType": 5126, "count": 3, "type": "VEC2"})
d["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = 2
d["meshes"][0]["primitives"][0]["material"] = 0
diffuse = png(2, 2, bytes([200, 60, 60, 255] * 2 + [60, 60, 200, 255] * 2))
spec_gloss = png(2, 2, bytes([255, 226, 156, 204, 56, 56, 56, 128] * 2))
d["images"] = [{"uri": "data:image/png;base64," + base64.b64encode(b).decode()} for b in (diffuse, spec_gloss)]
d["textures"] = [{"source": 0}, {"source": 1}]
d["extensionsUsed"] = ["KHR_materials_pbrSpecularGlossiness"]
d["materials"] = [{"extensions": {"KHR_materials_pbrSpecularGlossiness": {
    "diffuseTexture": {"index": 0}, "specularGlossinessTexture": {"index": 1}}}}]
write("valid_spec_gloss_textures.gltf", d)
d = base()
d["buffers"].append({"byteLength": 4})  # the BIN chunk's buffer: absent, and nothing reads it
open("valid_glb_unused_bin.glb", "wb").write(glb(d, None))
open("valid_glb_trailing_data.glb", "wb").write(glb(glb_doc(), DATA) + b"\0" * 16)

# --- invalid files the `gltf` crate would panic on -------------------------------------------
write("image_no_source.gltf", textured({"mimeType": "image/png"}))
d = textured({"bufferView": 0})
write("image_view_no_mime.gltf", d)

# Morph targets at rest: one target lifts the third vertex by 1; the mesh's default weight
# is 0.5, node 1 draws it with its own weight 1.0.
MORPH = struct.pack("<9f", 0, 0, 0, 0, 0, 0, 0, 1, 0)
d = base()
d["buffers"].append({"byteLength": len(MORPH), "uri": uri(MORPH)})
d["bufferViews"].append({"buffer": 1, "byteLength": 36})
d["accessors"].append({"bufferView": 2, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [0, 1, 0]})
d["meshes"][0]["primitives"][0]["targets"] = [{"POSITION": 2}]
d["meshes"][0]["weights"] = [0.5]
d["nodes"] = [{"mesh": 0}, {"mesh": 0, "weights": [1.0], "translation": [2, 0, 0]}]
d["scenes"] = [{"nodes": [0, 1]}]
write("valid_morph_targets.gltf", d)

# KHR_materials_variants: the triangle is red by default, green in "grass", blue in "sky".
d = base()
d["extensionsUsed"] = ["KHR_materials_variants"]
d["extensions"] = {"KHR_materials_variants": {"variants": [{"name": "grass"}, {"name": "sky"}]}}
d["materials"] = [{"pbrMetallicRoughness": {"baseColorFactor": c + [1]}, "extensions": {"KHR_materials_unlit": {}}} for c in ([1, 0, 0], [0, 1, 0], [0, 0, 1])]
d["extensionsUsed"].append("KHR_materials_unlit")
d["meshes"][0]["primitives"][0]["material"] = 0
d["meshes"][0]["primitives"][0]["extensions"] = {"KHR_materials_variants": {"mappings": [
    {"material": 1, "variants": [0]}, {"material": 2, "variants": [1]}]}}
write("valid_material_variants.gltf", d)
# KHR_animation_pointer: the triangle's base colour goes from red to blue over 2 s and a spot
# light's intensity falls from 4 to 1, by JSON pointer; the node turns a quarter about z by
# an ordinary channel (the render suite has goldens at 0 and 1 s).
d = base()
T = struct.pack("<2f", 0, 2)
COL = struct.pack("<8f", 1, 0, 0, 1, 0, 0, 1, 1)
INT = struct.pack("<2f", 4, 1)
ROT = struct.pack("<8f", 0, 0, 0, 1, 0, 0, 0.7071068, 0.7071068)
extra = T + COL + INT + ROT
d["buffers"][0] = {"byteLength": len(DATA + extra), "uri": uri(DATA + extra)}
offset = len(DATA)
for size, count, kind in [(8, 2, "SCALAR"), (32, 2, "VEC4"), (8, 2, "SCALAR"), (32, 2, "VEC4")]:
    d["bufferViews"].append({"buffer": 0, "byteOffset": offset, "byteLength": size})
    acc = {"bufferView": len(d["bufferViews"]) - 1, "componentType": 5126, "count": count, "type": kind}
    if len(d["accessors"]) == 2:
        acc["min"], acc["max"] = [0], [2]
    d["accessors"].append(acc)
    offset += size
d["extensionsUsed"] = ["KHR_animation_pointer", "KHR_lights_punctual"]
d["extensions"] = {"KHR_lights_punctual": {"lights": [
    {"type": "spot", "intensity": 4, "spot": {"innerConeAngle": 0.3, "outerConeAngle": 0.8}}]}}
d["scenes"][0]["nodes"] = [0, 1]
d["nodes"].append({"translation": [0.4, 0.4, 2], "extensions": {"KHR_lights_punctual": {"light": 0}}})
d["materials"] = [{"pbrMetallicRoughness": {"baseColorFactor": [1, 0, 0, 1], "metallicFactor": 0}}]
d["meshes"][0]["primitives"][0]["material"] = 0
pointer = lambda p: {"path": "pointer", "extensions": {"KHR_animation_pointer": {"pointer": p}}}
d["animations"] = [{"name": "fade", "samplers": [
    {"input": 2, "output": 3}, {"input": 2, "output": 4}, {"input": 2, "output": 5}],
    "channels": [
        {"sampler": 0, "target": pointer("/materials/0/pbrMetallicRoughness/baseColorFactor")},
        {"sampler": 1, "target": pointer("/extensions/KHR_lights_punctual/lights/0/intensity")},
        {"sampler": 2, "target": {"node": 0, "path": "rotation"}}]}]
write("valid_animation_pointer.gltf", d)
