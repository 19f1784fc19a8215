// Lighting a point (docs/equations.md S3.3, S3.5, S3.9): every light's ambient term and
// its diffuse and specular terms from the frame's model — brdf/phong.wgsl,
// brdf/cook_torrance.wgsl or brdf/gltf.wgsl, a pipeline constant picks — with distance
// attenuation, the spot factor and the shadow visibility V_i (shadows.wgsl), then the
// global ambient, emission and the environment.

#include "frame.wgsl"
#include "specialization.wgsl"
#include "environment.wgsl"
#include "shadows.wgsl"
#include "brdf/terms.wgsl"
#include "brdf/phong.wgsl"
#include "brdf/cook_torrance.wgsl"
#include "brdf/gltf.wgsl"

struct LightSample {
    // Unit vector from the point toward the light.
    l: vec3<f32>,
    // delta * delta' (attenuation times spot factor), S3.5.
    factor: f32,
}

// `kind` is the light's LIGHT_*; `attenuated`, whether its intensity falls off with distance
// (both pipeline constants: a branch on the light's uniforms alone would make lavapipe 22.3
// recompile the shader at every bind, docs/lavapipe.md).
fn sample_light(light: Light, kind: u32, attenuated: bool, p: vec3<f32>) -> LightSample {
    var out: LightSample;
    if kind == LIGHT_DIRECTIONAL {
        out.l = -normalize(light.direction.xyz);
        out.factor = 1.0;
        return out;
    }
    let to_light = light.position.xyz - p;
    let d = length(to_light);
    out.l = to_light / max(d, 1e-20);
    var delta = 1.0;
    if attenuated {
        let k = light.attenuation.xyz;
        delta = 1.0 / max(k.x + k.y * d + k.z * d * d, 1e-8);
    }
    var delta_spot = 1.0;
    if kind == LIGHT_SPOT {
        let cos_phi = dot(-out.l, normalize(light.direction.xyz));
        if cos_phi >= light.cos_cutoff {
            // Exponent 0: a uniform cone (pow(0, 0) is undefined).
            let c = light.spot_exponent;
            delta_spot = select(pow(max(cos_phi, 0.0), c), 1.0, c == 0.0);
        } else {
            delta_spot = 0.0;
        }
    }
    out.factor = delta * delta_spot;
    return out;
}

fn flag(bit: u32) -> f32 {
    return select(0.0, 1.0, lighting_flag(bit));
}

// The unit vector toward the viewer (S3.1).
fn view_vector(p: vec3<f32>) -> vec3<f32> {
    if lighting_flag(FLAG_LOCAL_VIEWER) {
        return normalize(-p);
    }
    return vec3<f32>(0.0, 0.0, 1.0);
}

// Light i's ambient, diffuse and specular terms (S3.9, S4.2) added to `acc`, with its
// attenuation, spot factor and shadow visibility.
fn add_light(acc: Shaded, i: u32, p: vec3<f32>, n: vec3<f32>, v: vec3<f32>, mat: Material, n_geom: vec3<f32>) -> Shaded {
    let model = LIGHTING_MODEL;
    let e_a = flag(FLAG_AMBIENT);
    let e_d = flag(FLAG_DIFFUSE);
    let e_s = flag(FLAG_SPECULAR);
    var out: Shaded;
    let light = frame.lights[i];
    let s = sample_light(light, light_kind(i), light_attenuated(i), p);
    let l = s.l;
    let ln = dot(l, n);
    let a_i = e_a * mat.ambient.rgb * light.ambient.rgb;
    var d_i = vec3<f32>(0.0);
    var s_i = vec3<f32>(0.0);
    if ln > 0.0 {
        var b: Shaded;
        if model == MODEL_GLTF {
            b = gltf_brdf(mat, n, l, v);
        } else if model == MODEL_COOK_TORRANCE {
            b = cook_torrance_brdf(mat, l, n, v, ln);
        } else {
            b = phong_brdf(mat, l, n, v, ln);
        }
        d_i = e_d * b.nonspec * light.diffuse;
        s_i = e_s * b.spec * light.specular;
    }
    // Only lights that can add something are looked up in their shadow map.
    var vis = 1.0;
    if ln > 0.0 && s.factor > 0.0 {
        vis = shadow_visibility(light, light_kind(i), shadow_kind(i), p, n_geom);
    }
    out.nonspec = acc.nonspec + s.factor * (a_i + vis * d_i);
    out.spec = acc.spec + s.factor * vis * s_i;
    return out;
}

// All lights at view-space point p with unit normal n (already flipped for two-sided
// lighting); shadow lookups use the geometric normal `n_geom` for their normal offset.
fn shade(p: vec3<f32>, n: vec3<f32>, mat_in: Material, n_geom: vec3<f32>) -> Shaded {
    let v = view_vector(p);
    let model = LIGHTING_MODEL;
    var mat = mat_in;
    if model == MODEL_COOK_TORRANCE {
        mat.emissive = mat.ct_emissive;
        mat.ambient = mat.ct_ambient;
        mat.diffuse = mat.ct_diffuse;
    }
    if model == MODEL_GLTF {
        // glTF has no ambient reflectivity: the diffuse colour stands in (S3.8 mapping).
        mat.ambient = mat.base_color.rgb * (1.0 - mat.metallic);
    }
    let e_a = flag(FLAG_AMBIENT);
    let e_d = flag(FLAG_DIFFUSE);
    let e_s = flag(FLAG_SPECULAR);
    var out: Shaded;
    out.nonspec = flag(FLAG_EMISSIVE) * mat.emissive.rgb + e_a * mat.ambient.rgb * frame.global_ambient.rgb;
    out.spec = vec3<f32>(0.0);
    for (var i = 0u; i < min(LIGHT_COUNT, MAX_LIGHTS); i = i + 1u) {
        out = add_light(out, i, p, n, v, mat, n_geom);
    }
    // The environment: a mirror term for Phong (docs/textures.md §6), split-sum image-based
    // lighting for Cook-Torrance and the glTF BRDF.
    if HAS_ENVIRONMENT {
        let r_world = view_to_world(2.0 * dot(v, n) * n - v);
        if model == MODEL_PHONG {
            out.spec = out.spec + e_s * mat.mirror.rgb * environment_radiance(r_world);
        } else {
            var f0 = mat.f0.rgb;
            var c_diff = mat.diffuse.rgb;
            var roughness = 0.0;
            var scale = mat.specular_scale.rgb;
            if model == MODEL_GLTF {
                let metallic = mat.metallic;
                f0 = mix(vec3<f32>(mat.dielectric_f0), mat.base_color.rgb, metallic);
                c_diff = mat.base_color.rgb * (1.0 - metallic);
                roughness = mat.roughness;
                scale = vec3<f32>(1.0);
            } else {
                // Beckmann m ≈ √2·α of GGX, and the maps are indexed by perceptual
                // roughness √α.
                roughness = sqrt(max(mat.beckmann_m, 1e-3) / sqrt(2.0));
            }
            let ab = environment_brdf(max(dot(n, v), 1e-4), roughness);
            out.spec = out.spec + e_s * scale * environment_prefiltered(r_world, roughness) * (f0 * ab.x + vec3<f32>(ab.y));
            out.nonspec = out.nonspec + e_d * c_diff * environment_irradiance(view_to_world(n));
        }
    }
    return out;
}
