// The glTF 2.0 metallic-roughness BRDF (glTF 2.0 Appendix B; the dielectric F0 from
// KHR_materials_ior): GGX D,
// height-correlated Smith visibility, Schlick F at v·h, Lambertian diffuse weighted by
// 1 − F; times n·l.

#include "frame.wgsl"
#include "brdf/terms.wgsl"
#include "brdf/fresnel.wgsl"

// Light direction l, normal n, view vector v: the diffuse and specular factors per unit
// light intensity; alpha = max(roughness², 1e-3).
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
    let metallic = mat.metallic;
    let alpha = max(mat.roughness * mat.roughness, 1e-3);
    let a2 = alpha * alpha;
    let base = mat.base_color.rgb;
    let f0 = mix(vec3<f32>(mat.dielectric_f0), base, metallic);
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
