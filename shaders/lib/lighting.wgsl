// The course's lighting models, line by line from docs/equations.md: Phong (S3.9),
// Cook-Torrance as the book states it (S4.2-S4.5), and the glTF 2.0 metallic-roughness BRDF.
// Shadow visibility V_i comes from shadows.wgsl, evaluated per light inside the loop.

#include "frame.wgsl"
#include "specialization.wgsl"
#include "environment.wgsl"
#include "shadows.wgsl"

const PI: f32 = 3.14159265358979;

// pow(x, f) with the robust rules of S3.9: 1 when f = 0, 0 when x <= 0. (f is a material's:
// it picks with select(), never a branch, docs/lavapipe.md.)
fn safe_pow(x: f32, f: f32) -> f32 {
    if x <= 0.0 {
        return select(0.0, 1.0, f == 0.0);
    }
    return select(pow(x, f), 1.0, f == 0.0);
}

// x^5 by multiplication (Schlick's Fresnel): pow() costs an exp2 and a log2 per lane on a
// software rasterizer.
fn pow5(x: f32) -> f32 {
    let x2 = x * x;
    return x2 * x2 * x;
}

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
        if cos_phi >= light.direction.w {
            // Exponent 0: a uniform cone (pow(0, 0) is undefined).
            let c = light.ambient.w;
            delta_spot = select(pow(max(cos_phi, 0.0), c), 1.0, c == 0.0);
        } else {
            delta_spot = 0.0;
        }
    }
    out.factor = delta * delta_spot;
    return out;
}

struct Shaded {
    // Emissive + ambient + diffuse: what a colour texture modulates.
    nonspec: vec3<f32>,
    // Specular.
    spec: vec3<f32>,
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

// Phong's specular factor S_i for one light (S3.9).
fn phong_specular_factor(l: vec3<f32>, n: vec3<f32>, v: vec3<f32>, ln: f32, f: f32) -> f32 {
    var base = 0.0;
    if lighting_flag(FLAG_HALFWAY) {
        let hh = l + v;
        if length(hh) >= 1e-6 {
            base = max(dot(normalize(hh), n), 0.0);
        }
    } else {
        base = max(dot(2.0 * ln * n - l, v), 0.0);
    }
    return safe_pow(base, f);
}

// Beckmann D (S4.3).
fn beckmann(cos_psi: f32, m_in: f32) -> f32 {
    let m = max(m_in, 1e-3);
    if cos_psi < 1e-4 {
        return 0.0;
    }
    let c2 = cos_psi * cos_psi;
    let tan2 = (1.0 - c2) / c2;
    return exp(-tan2 / (m * m)) / (PI * m * m * c2 * c2);
}

// G/(n·v), the robust closed forms of S4.4 (ComputeG with the non-coplanar fix).
fn g_over_nv(n: vec3<f32>, l: vec3<f32>, v: vec3<f32>) -> f32 {
    let nl = dot(n, l);
    let nv = dot(n, v);
    if nv <= 1e-6 || nl <= 1e-6 {
        return 0.0;
    }
    let lv = l + v;
    if length(lv) == 0.0 {
        return 1.0 / nv;
    }
    let h = normalize(lv);
    let vl = dot(v, l);
    let n0 = nl * l + nv * v - vl * nv * l - vl * nl * v;
    let n0_len = length(n0);
    if n0_len <= 1e-12 {
        // m = h: use G/(n·v) directly (G = 1 in practice).
        return 1.0 / nv;
    }
    let m = n0 / n0_len;
    let h_opp = 2.0 * dot(m, h) * m - h;
    if dot(v, h_opp) >= 0.0 || dot(m, v) >= dot(m, l) {
        return 1.0 / nv;
    }
    if dot(l, h_opp) >= 0.0 {
        return 2.0 * dot(m, h) / (dot(h, v) * dot(n, m));
    }
    return 1.0 / nl;
}

// The full unpolarised Fresnel equation (IV.29) for one channel, with the guards of S4.5
// (η = 1 picked with select(): η is a material's, docs/lavapipe.md).
fn fresnel_full(c_in: f32, eta: f32) -> f32 {
    let c = clamp(c_in, 0.0, 1.0);
    let g2 = eta * eta + c * c - 1.0;
    if g2 <= 0.0 {
        return select(1.0, 0.0, abs(eta - 1.0) < 1e-6);
    }
    let g = sqrt(g2);
    let a = (g - c) / (g + c);
    let b = (c * (g + c) - 1.0) / (c * (g - c) + 1.0);
    return select(clamp(0.5 * a * a * (1.0 + b * b), 0.0, 1.0), 0.0, abs(eta - 1.0) < 1e-6);
}

// Schlick's approximation or the full equation, as the material says (a pipeline constant).
fn cook_torrance_fresnel(mat: Material, c: f32) -> vec3<f32> {
    if MATERIAL_SCHLICK {
        let f0 = mat.f0.rgb;
        return f0 + (vec3<f32>(1.0) - f0) * pow5(1.0 - clamp(c, 0.0, 1.0));
    }
    return vec3<f32>(
        fresnel_full(c, mat.ior.r),
        fresnel_full(c, mat.ior.g),
        fresnel_full(c, mat.ior.b),
    );
}

// glTF 2.0 metallic-roughness BRDF (glTF 2.0 Appendix B): GGX D, height-correlated Smith
// visibility, Schlick F at v·h, Lambertian diffuse weighted by 1 − F; times n·l. Returns
// (diffuse, specular) factors per unit light intensity; alpha = max(roughness², 1e-3).
fn gltf_brdf(mat: Material, n: vec3<f32>, l: vec3<f32>, v: vec3<f32>) -> Shaded {
    var out: Shaded;
    out.nonspec = vec3<f32>(0.0);
    out.spec = vec3<f32>(0.0);
    let nl = dot(n, l);
    let nv = dot(n, v);
    if nl <= 0.0 {
        return out;
    }
    let lv = l + v;
    var h = vec3<f32>(0.0);
    if length(lv) > 0.0 {
        h = normalize(lv);
    }
    let metallic = mat.ior.w;
    let roughness = mat.specular_scale.w;
    let alpha = max(roughness * roughness, 1e-3);
    let a2 = alpha * alpha;
    let base = mat.base_color.rgb;
    let f0 = mix(vec3<f32>(0.04), base, metallic);
    let f = f0 + (vec3<f32>(1.0) - f0) * pow5(clamp(1.0 - dot(v, h), 0.0, 1.0));
    let c_diff = base * (1.0 - metallic);
    out.nonspec = (vec3<f32>(1.0) - f) * c_diff / PI * nl;
    let nh = dot(n, h);
    if nv > 0.0 && nh > 0.0 {
        let t = nh * nh * (a2 - 1.0) + 1.0;
        let d = a2 / (PI * t * t);
        let gv = nl * sqrt(nv * nv * (1.0 - a2) + a2);
        let gl = nv * sqrt(nl * nl * (1.0 - a2) + a2);
        out.spec = f * d * (0.5 / (gv + gl)) * nl;
    }
    return out;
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
        if model == MODEL_GLTF {
            let b = gltf_brdf(mat, n, l, v);
            d_i = e_d * b.nonspec * light.diffuse.rgb;
            s_i = e_s * b.spec * light.specular.rgb;
        } else {
            d_i = e_d * mat.diffuse.rgb * light.diffuse.rgb * ln;
            if model == MODEL_COOK_TORRANCE {
                let nv = dot(n, v);
                if nv > 0.0 {
                    let h = normalize(l + v);
                    let d = beckmann(dot(n, h), mat.diffuse.w);
                    let f = cook_torrance_fresnel(mat, dot(l, h));
                    s_i = e_s * mat.specular_scale.rgb * f * light.specular.rgb * (d * ln * g_over_nv(n, l, v));
                }
            } else {
                let sf = phong_specular_factor(l, n, v, ln, mat.emissive.w);
                let beta = mat.ambient.w * pow5(1.0 - ln);
                let rs = mix(mat.specular.rgb, vec3<f32>(1.0), beta);
                s_i = e_s * rs * light.specular.rgb * sf;
            }
        }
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
        mat.emissive = vec4<f32>(mat.ct_emissive.rgb, mat.emissive.w);
        mat.ambient = vec4<f32>(mat.ct_ambient.rgb, mat.ambient.w);
        mat.diffuse = vec4<f32>(mat.ct_diffuse.rgb, mat.diffuse.w);
    }
    if model == MODEL_GLTF {
        // glTF has no ambient reflectivity: the diffuse colour stands in (S3.8 mapping).
        mat.ambient = vec4<f32>(mat.base_color.rgb * (1.0 - mat.ior.w), mat.ambient.w);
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
                let metallic = mat.ior.w;
                f0 = mix(vec3<f32>(0.04), mat.base_color.rgb, metallic);
                c_diff = mat.base_color.rgb * (1.0 - metallic);
                roughness = mat.specular_scale.w;
                scale = vec3<f32>(1.0);
            } else {
                // Beckmann m ≈ √2·α of GGX, and the maps are indexed by perceptual
                // roughness √α.
                roughness = sqrt(max(mat.diffuse.w, 1e-3) / sqrt(2.0));
            }
            let ab = environment_brdf(max(dot(n, v), 1e-4), roughness);
            out.spec = out.spec + e_s * scale * environment_prefiltered(r_world, roughness) * (f0 * ab.x + vec3<f32>(ab.y));
            out.nonspec = out.nonspec + e_d * c_diff * environment_irradiance(view_to_world(n));
        }
    }
    return out;
}
