// What every BRDF of this folder returns for one light: its diffuse and specular factors per
// unit light intensity (the caller multiplies by the light's colours, the attenuation, the
// spot factor and the shadow visibility: lighting.wgsl `add_light`).

const PI: f32 = 3.14159265358979;

struct Shaded {
    // Emissive + ambient + diffuse: what a colour texture modulates.
    nonspec: vec3<f32>,
    // Specular.
    spec: vec3<f32>,
}
