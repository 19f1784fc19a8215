//! Skins and animations → plain keyframe data.

use glam::Mat4;
use gltf::accessor::Dimensions;

use super::accessors::{dims_components, Reader};
use crate::error::SceneError;
use crate::model::{AnimatedProperty, Animation, AnimationSampler, Channel, Interpolation, Skin};

/// Converts the skins; inverse bind matrices default to identity.
pub(crate) fn load_skins(doc: &gltf::Document, reader: &Reader) -> Result<Vec<Skin>, SceneError> {
    let mut out = Vec::new();
    for s in doc.skins() {
        let joints: Vec<usize> = s.joints().map(|j| j.index()).collect();
        let inverse_bind_matrices = match s.inverse_bind_matrices() {
            Some(acc) => {
                let f = reader.floats(&acc, &[Dimensions::Mat4], "inverseBindMatrices")?;
                let m: Vec<Mat4> = f.chunks_exact(16).map(Mat4::from_cols_slice).collect();
                if m.len() < joints.len() {
                    return Err(SceneError::BadAccessor {
                        file: reader.file.clone(),
                        accessor: acc.index(),
                        reason: format!(
                            "{} inverse bind matrices for {} joints",
                            m.len(),
                            joints.len()
                        ),
                    });
                }
                m
            }
            None => vec![Mat4::IDENTITY; joints.len()],
        };
        out.push(Skin {
            name: s.name().map(str::to_owned),
            joints,
            inverse_bind_matrices,
            skeleton: s.skeleton().map(|n| n.index()),
        });
    }
    Ok(out)
}

/// Converts the animations.
pub(crate) fn load_animations(
    doc: &gltf::Document,
    reader: &Reader,
) -> Result<Vec<Animation>, SceneError> {
    let mut out = Vec::new();
    for a in doc.animations() {
        let mut samplers = Vec::new();
        for s in a.samplers() {
            let input = s.input();
            let times = reader.floats(&input, &[Dimensions::Scalar], "animation input")?;
            if times.iter().any(|t| !t.is_finite()) {
                return Err(SceneError::BadAccessor {
                    file: reader.file.clone(),
                    accessor: input.index(),
                    reason: "non-finite keyframe time".into(),
                });
            }
            let output = s.output();
            let values = reader.floats(
                &output,
                &[Dimensions::Scalar, Dimensions::Vec3, Dimensions::Vec4],
                "animation output",
            )?;
            let interpolation = match s.interpolation() {
                gltf::animation::Interpolation::Linear => Interpolation::Linear,
                gltf::animation::Interpolation::Step => Interpolation::Step,
                gltf::animation::Interpolation::CubicSpline => Interpolation::CubicSpline,
            };
            let per_key = if interpolation == Interpolation::CubicSpline {
                3
            } else {
                1
            };
            let keys = times.len() * per_key;
            let components = if output.dimensions() == Dimensions::Scalar {
                // Morph weights: several scalars per keyframe.
                if keys == 0 || values.len() % keys != 0 {
                    0
                } else {
                    values.len() / keys
                }
            } else {
                dims_components(output.dimensions())
            };
            if components == 0 || values.len() != keys * components {
                return Err(SceneError::BadAccessor {
                    file: reader.file.clone(),
                    accessor: output.index(),
                    reason: format!(
                        "{} output values do not match {} keyframes",
                        values.len(),
                        times.len()
                    ),
                });
            }
            samplers.push(AnimationSampler {
                interpolation,
                times,
                values,
                components,
            });
        }
        let channels = a
            .channels()
            .map(|c| Channel {
                node: c.target().node().index(),
                property: match c.target().property() {
                    gltf::animation::Property::Translation => AnimatedProperty::Translation,
                    gltf::animation::Property::Rotation => AnimatedProperty::Rotation,
                    gltf::animation::Property::Scale => AnimatedProperty::Scale,
                    gltf::animation::Property::MorphTargetWeights => AnimatedProperty::MorphWeights,
                },
                sampler: c.sampler().index(),
            })
            .collect();
        out.push(Animation {
            name: a.name().map(str::to_owned),
            channels,
            pointers: Vec::new(),
            samplers,
        });
    }
    Ok(out)
}
