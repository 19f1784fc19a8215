// Shared code of the environment-map compute passes (docs/textures.md §6) and of image-based
// lighting (split-sum). Every name starts with `ibl_`/`IBL_` so this file can be included
// beside lighting.wgsl.

const IBL_PI: f32 = 3.14159265358979;

// The direction through the point (s, t) ∈ [0,1]² of cube face `face` (layer order +X, −X,
// +Y, −Y, +Z, −Z), Vulkan's cube-map convention (docs/textures.md §6), normalised.
fn ibl_cube_direction(face: u32, st: vec2<f32>) -> vec3<f32> {
    let sc = 2.0 * st.x - 1.0;
    let tc = 2.0 * st.y - 1.0;
    var d: vec3<f32>;
    switch face {
        case 0u: {
            d = vec3<f32>(1.0, -tc, -sc);
        }
        case 1u: {
            d = vec3<f32>(-1.0, -tc, sc);
        }
        case 2u: {
            d = vec3<f32>(sc, 1.0, tc);
        }
        case 3u: {
            d = vec3<f32>(sc, -1.0, -tc);
        }
        case 4u: {
            d = vec3<f32>(sc, -tc, 1.0);
        }
        default: {
            d = vec3<f32>(-sc, -tc, -1.0);
        }
    }
    return normalize(d);
}

// The direction through the centre of texel `texel` of a face `size` texels wide.
fn ibl_cube_texel_direction(face: u32, texel: vec2<u32>, size: u32) -> vec3<f32> {
    return ibl_cube_direction(face, (vec2<f32>(texel) + vec2<f32>(0.5)) / f32(size));
}

// ashlight's equirectangular convention for a y-up world: u = atan2(x, −z)/2π + 1/2,
// v = acos(y)/π (top row = up, image centre = −z).
fn ibl_direction_to_equirect_uv(d: vec3<f32>) -> vec2<f32> {
    let u = atan2(d.x, -d.z) / (2.0 * IBL_PI) + 0.5;
    let v = acos(clamp(d.y, -1.0, 1.0)) / IBL_PI;
    return vec2<f32>(u, v);
}

// Point i of an n-point Hammersley set in [0,1)².
fn ibl_hammersley(i: u32, n: u32) -> vec2<f32> {
    return vec2<f32>(f32(i) / f32(n), f32(reverseBits(i)) * 2.3283064365386963e-10);
}

// An orthonormal frame whose third column is `n`: tangent-space vectors to world space.
fn ibl_tangent_frame(n: vec3<f32>) -> mat3x3<f32> {
    var up = vec3<f32>(0.0, 0.0, 1.0);
    if abs(n.z) > 0.999 {
        up = vec3<f32>(1.0, 0.0, 0.0);
    }
    let t = normalize(cross(up, n));
    let b = cross(n, t);
    return mat3x3<f32>(t, b, n);
}

// A GGX-distributed half vector in tangent space (z = normal) for α = roughness².
fn ibl_importance_sample_ggx(xi: vec2<f32>, alpha: f32) -> vec3<f32> {
    let phi = 2.0 * IBL_PI * xi.x;
    let a2 = alpha * alpha;
    let cos_theta = sqrt((1.0 - xi.y) / (1.0 + (a2 - 1.0) * xi.y));
    let sin_theta = sqrt(max(1.0 - cos_theta * cos_theta, 0.0));
    return vec3<f32>(sin_theta * cos(phi), sin_theta * sin(phi), cos_theta);
}

// A cosine-distributed direction in tangent space (pdf = cos θ / π).
fn ibl_sample_cosine(xi: vec2<f32>) -> vec3<f32> {
    let phi = 2.0 * IBL_PI * xi.x;
    let cos_theta = sqrt(1.0 - xi.y);
    let sin_theta = sqrt(xi.y);
    return vec3<f32>(sin_theta * cos(phi), sin_theta * sin(phi), cos_theta);
}

// The GGX normal distribution D(h) for α = roughness².
fn ibl_d_ggx(n_dot_h: f32, alpha: f32) -> f32 {
    let a2 = alpha * alpha;
    let d = n_dot_h * n_dot_h * (a2 - 1.0) + 1.0;
    return a2 / (IBL_PI * d * d);
}

// Smith–Schlick-GGX geometry term with the image-based-lighting k = α/2 (Karis 2013).
fn ibl_g_smith(n_dot_v: f32, n_dot_l: f32, roughness: f32) -> f32 {
    let k = roughness * roughness / 2.0;
    let gv = n_dot_v / (n_dot_v * (1.0 - k) + k);
    let gl = n_dot_l / (n_dot_l * (1.0 - k) + k);
    return gv * gl;
}

// The mip level of a cube `face_size` texels wide whose texel solid angle matches one of
// `count` samples drawn with density `pdf` (GPU Gems 3, ch. 20), biased by one level.
fn ibl_source_lod(pdf: f32, count: u32, face_size: u32) -> f32 {
    let sa_sample = 1.0 / (f32(count) * max(pdf, 1e-6));
    let sa_texel = 4.0 * IBL_PI / (6.0 * f32(face_size) * f32(face_size));
    return max(0.5 * log2(sa_sample / sa_texel) + 1.0, 0.0);
}
