// Fresnel reflectance: Schlick's approximation and the full unpolarised equation
// (docs/equations.md S3.4, S4.5; Buss IV.29).

// x^5 by multiplication: pow() costs an exp2 and a log2 per lane on a software rasterizer.
fn pow5(x: f32) -> f32 {
    let x2 = x * x;
    return x2 * x2 * x;
}

// Schlick's approximation for reflectance f0 at normal incidence, at cos θ = c.
fn fresnel_schlick(f0: vec3<f32>, c: f32) -> vec3<f32> {
    return f0 + (vec3<f32>(1.0) - f0) * pow5(1.0 - clamp(c, 0.0, 1.0));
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
