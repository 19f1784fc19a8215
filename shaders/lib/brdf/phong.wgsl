// The Phong lighting model's diffuse and specular terms for one light (docs/equations.md
// S3.2, S3.4, S3.9; Buss §IV.1-IV.5, eq. IV.12), with the Phong or the halfway-vector specular form and
// Schlick's Fresnel when the material asks for it.

#include "frame.wgsl"
#include "specialization.wgsl"
#include "brdf/terms.wgsl"
#include "brdf/fresnel.wgsl"

// pow(x, f) with the robust rules of S3.9: 1 when f = 0, 0 when x <= 0. (f is a material's:
// it picks with select(), never a branch, docs/lavapipe.md.)
fn safe_pow(x: f32, f: f32) -> f32 {
    if x <= 0.0 {
        return select(0.0, 1.0, f == 0.0);
    }
    return select(pow(x, f), 1.0, f == 0.0);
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

// Light direction l, normal n, view vector v, ln = l·n > 0: ρ_d (l·n) and the specular
// reflectivity (ρ_s, moved toward 1 by Schlick's Fresnel when u_F = 1) times S_i.
fn phong_brdf(mat: Material, l: vec3<f32>, n: vec3<f32>, v: vec3<f32>, ln: f32) -> Shaded {
    var out: Shaded;
    out.nonspec = mat.diffuse * ln;
    let sf = phong_specular_factor(l, n, v, ln, mat.shininess);
    let beta = mat.phong_fresnel * pow5(1.0 - ln);
    out.spec = mix(mat.specular, vec3<f32>(1.0), beta) * sf;
    return out;
}
