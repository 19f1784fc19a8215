// The Cook-Torrance model as the course states it (docs/equations.md S4.2-S4.5; Buss
// §IV.6): Lambertian diffuse, and the microfacet specular term s·F·D·G/(n·v) with the
// Beckmann distribution D, the geometric attenuation G and Schlick's or the full Fresnel F.

#include "frame.wgsl"
#include "specialization.wgsl"
#include "brdf/terms.wgsl"
#include "brdf/fresnel.wgsl"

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

// Schlick's approximation or the full equation, as the material says (a pipeline constant).
fn cook_torrance_fresnel(mat: Material, c: f32) -> vec3<f32> {
    if MATERIAL_SCHLICK {
        return fresnel_schlick(mat.f0, c);
    }
    return vec3<f32>(
        fresnel_full(c, mat.ior.r),
        fresnel_full(c, mat.ior.g),
        fresnel_full(c, mat.ior.b),
    );
}

// Light direction l, normal n, view vector v, ln = l·n > 0: ρ_d (l·n), and s·F·D·(l·n)·G/(n·v)
// where the viewer sees the front (n·v > 0).
fn cook_torrance_brdf(mat: Material, l: vec3<f32>, n: vec3<f32>, v: vec3<f32>, ln: f32) -> Shaded {
    var out: Shaded;
    out.nonspec = mat.diffuse * ln;
    out.spec = vec3<f32>(0.0);
    let nv = dot(n, v);
    if nv > 0.0 {
        let h = normalize(l + v);
        let d = beckmann(dot(n, h), mat.beckmann_m);
        let f = cook_torrance_fresnel(mat, dot(l, h));
        out.spec = mat.specular_scale * f * (d * ln * g_over_nv(n, l, v));
    }
    return out;
}
