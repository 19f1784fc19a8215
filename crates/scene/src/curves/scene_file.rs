//! The curves-and-surfaces scene format (docs/curves.md §6): a TOML file of materials,
//! B-spline/NURBS curves (drawn as line strips), NURBS surfaces and surfaces of revolution
//! (tessellated), checked into typed errors that name the item and the rule it breaks.
//!
//! ```toml
//! [[material]]
//! name = "red"
//! color = [0.8, 0.1, 0.1]
//!
//! [[surface]]            # a NURBS surface: rows × columns homogeneous points [x, y, z, w]
//! material = "red"
//! degree = [2, 2]
//! knots_u = [0, 0, 0, 1, 1, 1]
//! knots_v = [0, 0, 0, 1, 1, 1]
//! points = [[[0,0,0,1], [1,0,0,1], [2,0,0,1]], [[0,1,0,1], [1,1,1,1], [2,1,0,1]], [[0,2,0,1], [1,2,0,1], [2,2,0,1]]]
//!
//! [[revolution]]         # a profile (x = radius, y = height) revolved about y
//! degree = 3
//! knots = [0, 0, 0, 0, 1, 1, 1, 1]
//! points = [[0.5, 0], [1, 0.5], [0.3, 1], [0.6, 1.5]]
//!
//! [[curve]]              # points [x, y, z] or [x, y, z, w]
//! degree = 3
//! knots = [0, 0, 0, 0, 1, 2, 2, 2, 2]
//! points = [[0, 0, 0], [1, 1, 0], [2, -1, 0], [3, 1, 0], [4, 0, 0]]
//! ```

use super::{weighted, BSpline, CurveError, KnotVector, NurbsSurface};
use glam::{DVec3, DVec4, Vec3};
use serde::Deserialize;

/// A material of the file: a colour (linear RGB) and how shiny.
#[derive(Clone, Debug, PartialEq)]
pub struct CurveMaterial {
    /// Its name (items refer to it).
    pub name: String,
    /// Diffuse colour.
    pub color: Vec3,
    /// Phong shininess.
    pub shininess: f32,
}

/// A surface of the file, tessellated into `cells`.
#[derive(Clone, Debug, PartialEq)]
pub struct FileSurface {
    /// The surface.
    pub surface: NurbsSurface,
    /// Index into [`CurveScene::materials`].
    pub material: usize,
    /// Grid cells along `u` and `v`.
    pub cells: (u32, u32),
}

/// A curve of the file.
#[derive(Clone, Debug, PartialEq)]
pub struct FileCurve {
    /// The curve.
    pub curve: BSpline,
    /// Index into [`CurveScene::materials`].
    pub material: usize,
    /// Line segments drawn along it.
    pub segments: u32,
}

/// A curves-and-surfaces scene.
#[derive(Clone, Debug, PartialEq)]
pub struct CurveScene {
    /// The materials (a default white one when the file names none).
    pub materials: Vec<CurveMaterial>,
    /// The surfaces (revolutions included).
    pub surfaces: Vec<FileSurface>,
    /// The curves.
    pub curves: Vec<FileCurve>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    #[serde(default)]
    material: Vec<RawMaterial>,
    #[serde(default)]
    surface: Vec<RawSurface>,
    #[serde(default)]
    revolution: Vec<RawRevolution>,
    #[serde(default)]
    curve: Vec<RawCurve>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMaterial {
    name: String,
    color: [f32; 3],
    #[serde(default = "default_shininess")]
    shininess: f32,
}

fn default_shininess() -> f32 {
    32.0
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSurface {
    material: Option<String>,
    degree: [usize; 2],
    knots_u: Vec<f64>,
    knots_v: Vec<f64>,
    points: Vec<Vec<[f64; 4]>>,
    cells: Option<[u32; 2]>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRevolution {
    material: Option<String>,
    degree: usize,
    knots: Vec<f64>,
    /// `[radius, height]` or `[radius, height, weight]`.
    points: Vec<Vec<f64>>,
    cells: Option<[u32; 2]>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCurve {
    material: Option<String>,
    degree: usize,
    knots: Vec<f64>,
    /// `[x, y, z]` or `[x, y, z, w]` (a NURBS curve's weight).
    points: Vec<Vec<f64>>,
    segments: Option<u32>,
}

/// The most cells along a direction, and segments along a curve.
const MAX_CELLS: u32 = 1024;

/// A problem with a named item of the file.
fn at(item: &str) -> impl Fn(CurveError) -> String + '_ {
    move |e| format!("{item}: {e}")
}

/// The largest scene file read (a file of curves is small; a bigger one is refused before it
/// is read).
const MAX_FILE_BYTES: u64 = 64 << 20;

impl CurveScene {
    /// Reads and checks the scene file at `path`.
    pub fn load(path: &std::path::Path) -> Result<Self, crate::SceneError> {
        let bad = |reason: String| crate::SceneError::BadCurveFile {
            file: path.to_owned(),
            reason,
        };
        let size = std::fs::metadata(path)
            .map_err(|e| bad(e.to_string()))?
            .len();
        if size > MAX_FILE_BYTES {
            return Err(bad(format!(
                "{size} bytes; at most {MAX_FILE_BYTES} are read"
            )));
        }
        let text = std::fs::read_to_string(path).map_err(|e| bad(e.to_string()))?;
        Self::parse(&text).map_err(bad)
    }

    /// Parses and checks a scene file's text; an error names the item and the rule.
    pub fn parse(text: &str) -> Result<Self, String> {
        let raw: RawFile = toml::from_str(text).map_err(|e| e.message().to_owned())?;
        let mut materials: Vec<CurveMaterial> = raw
            .material
            .iter()
            .map(|m| CurveMaterial {
                name: m.name.clone(),
                color: Vec3::from(m.color),
                shininess: m.shininess,
            })
            .collect();
        if let Some(m) = materials
            .iter()
            .find(|m| !m.color.is_finite() || m.color.min_element() < 0.0)
        {
            return Err(format!(
                "material {:?}: colours must be finite and not negative",
                m.name
            ));
        }
        if materials.is_empty() {
            materials.push(CurveMaterial {
                name: "default".into(),
                color: Vec3::splat(0.8),
                shininess: default_shininess(),
            });
        }
        let lookup = Lookup {
            materials: &materials,
        };
        let mut surfaces: Vec<FileSurface> = raw
            .surface
            .iter()
            .enumerate()
            .map(|(i, s)| lookup.surface(&format!("surface {i}"), s))
            .collect::<Result<_, _>>()?;
        for (i, r) in raw.revolution.iter().enumerate() {
            surfaces.push(lookup.revolution(&format!("revolution {i}"), r)?);
        }
        let curves: Vec<FileCurve> = raw
            .curve
            .iter()
            .enumerate()
            .map(|(i, c)| lookup.curve(&format!("curve {i}"), c))
            .collect::<Result<_, _>>()?;
        if surfaces.is_empty() && curves.is_empty() {
            return Err("the file has no [[surface]], [[revolution]] or [[curve]]".into());
        }
        Ok(Self {
            materials,
            surfaces,
            curves,
        })
    }
}

/// What the file's items are checked against: its materials.
struct Lookup<'a> {
    materials: &'a [CurveMaterial],
}

impl Lookup<'_> {
    /// The index of the material `name` names (the first when none is named).
    fn material(&self, name: &Option<String>, item: &str) -> Result<usize, String> {
        match name {
            None => Ok(0),
            Some(n) => self
                .materials
                .iter()
                .position(|m| &m.name == n)
                .ok_or_else(|| format!("{item}: no material named {n:?}")),
        }
    }

    /// Grid cells, each direction in `1..=MAX_CELLS` (default 32 × 64).
    fn cells(c: Option<[u32; 2]>, item: &str) -> Result<(u32, u32), String> {
        let [u, v] = c.unwrap_or([32, 64]);
        if u == 0 || v == 0 || u > MAX_CELLS || v > MAX_CELLS {
            return Err(format!("{item}: cells must be between 1 and {MAX_CELLS}"));
        }
        Ok((u, v))
    }

    fn surface(&self, item: &str, s: &RawSurface) -> Result<FileSurface, String> {
        let rows = s.points.len();
        let columns = s.points.first().map_or(0, Vec::len);
        if s.points.iter().any(|r| r.len() != columns) {
            return Err(format!(
                "{item}: every row of points must have {columns} points"
            ));
        }
        let net: Vec<DVec4> = s.points.iter().flatten().map(|p| DVec4::from(*p)).collect();
        let ku = KnotVector::new(s.knots_u.clone()).map_err(at(item))?;
        let kv = KnotVector::new(s.knots_v.clone()).map_err(at(item))?;
        let surface = NurbsSurface::new((s.degree[0], s.degree[1]), (ku, kv), (rows, columns), net)
            .map_err(at(item))?;
        Ok(FileSurface {
            surface,
            material: self.material(&s.material, item)?,
            cells: Self::cells(s.cells, item)?,
        })
    }

    fn revolution(&self, item: &str, r: &RawRevolution) -> Result<FileSurface, String> {
        let points = homogeneous(&r.points, 2).map_err(|e| format!("{item}: {e}"))?;
        let knots = KnotVector::new(r.knots.clone()).map_err(at(item))?;
        let profile = BSpline::new(r.degree, knots, points).map_err(at(item))?;
        Ok(FileSurface {
            surface: super::revolve(&profile).map_err(at(item))?,
            material: self.material(&r.material, item)?,
            cells: Self::cells(r.cells, item)?,
        })
    }

    fn curve(&self, item: &str, c: &RawCurve) -> Result<FileCurve, String> {
        let points = homogeneous(&c.points, 3).map_err(|e| format!("{item}: {e}"))?;
        let knots = KnotVector::new(c.knots.clone()).map_err(at(item))?;
        let curve = BSpline::new(c.degree, knots, points).map_err(at(item))?;
        let segments = c.segments.unwrap_or(256);
        if segments == 0 || segments > MAX_CELLS * 16 {
            return Err(format!(
                "{item}: segments must be between 1 and {}",
                MAX_CELLS * 16
            ));
        }
        Ok(FileCurve {
            curve,
            material: self.material(&c.material, item)?,
            segments,
        })
    }
}

/// `points` of `dims` coordinates (and an optional weight after them) as homogeneous points
/// in 3-D (missing coordinates 0).
fn homogeneous(points: &[Vec<f64>], dims: usize) -> Result<Vec<DVec4>, String> {
    points
        .iter()
        .enumerate()
        .map(|(i, p)| {
            if p.len() != dims && p.len() != dims + 1 {
                return Err(format!(
                    "point {i} has {} numbers: give {dims}, or {} with a weight",
                    p.len(),
                    dims + 1
                ));
            }
            let mut xyz = [0.0; 3];
            xyz[..dims].copy_from_slice(&p[..dims]);
            let w = p.get(dims).copied().unwrap_or(1.0);
            Ok(weighted(DVec3::from(xyz), w))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"
[[material]]
name = "red"
color = [0.8, 0.1, 0.1]

[[revolution]]
material = "red"
degree = 3
knots = [0, 0, 0, 0, 1, 1, 1, 1]
points = [[0.5, 0], [1, 0.5], [0.3, 1], [0.6, 1.5]]
cells = [16, 32]

[[curve]]
degree = 2
knots = [0, 0, 0, 1, 1, 2, 2, 2]
points = [[0, 1, 0, 1], [1, 0, 0, 0.7071067811865476], [0, -1, 0, 1], [-1, 0, 0, 0.7071067811865476], [0, 1, 0, 1]]
"#;

    #[test]
    fn a_scene_file_parses_into_checked_surfaces_and_curves() {
        let s = CurveScene::parse(GOOD).unwrap();
        assert_eq!(s.surfaces.len(), 1);
        assert_eq!(s.surfaces[0].material, 0);
        assert_eq!(s.surfaces[0].cells, (16, 32));
        assert_eq!(s.curves.len(), 1);
        assert_eq!(
            s.curves[0].material, 0,
            "the first material when none is named"
        );
    }

    #[test]
    fn broken_files_name_the_item_and_the_rule() {
        let err = |text: &str| CurveScene::parse(text).unwrap_err();
        let e = err("[[curve]]\ndegree = 2\nknots = [0, 0, 1, 0.5, 1, 1]\npoints = [[0,0,0],[1,0,0],[2,0,0]]\n");
        assert!(e.starts_with("curve 0: knot 3 (0.5) is smaller"), "{e}");
        let e = err(
            "[[curve]]\ndegree = 2\nknots = [0, 0, 0, 1, 1]\npoints = [[0,0,0],[1,0,0],[2,0,0]]\n",
        );
        assert!(
            e.contains("curve 0: 5 knots for 3 control points of degree 2: needs 6"),
            "{e}"
        );
        let e = err("[[curve]]\ndegree = 0\nknots = [0, 1]\npoints = [[0,0,0]]\n");
        assert!(e.contains("degree 0 is outside"), "{e}");
        let e =
            err("[[curve]]\ndegree = 1\nknots = [0, 0, 1, 1]\npoints = [[0,0,0,0],[1,0,0,1]]\n");
        assert!(e.contains("weights must be positive"), "{e}");
        let e = err("[[curve]]\nmaterial = \"gold\"\ndegree = 1\nknots = [0, 0, 1, 1]\npoints = [[0,0,0],[1,0,0]]\n");
        assert!(e.contains("no material named \"gold\""), "{e}");
        let e = err("[[curve]]\ndegree = 1\nknots = [0, 0, 1, 1]\npoints = [[0,0],[1,0]]\n");
        assert!(e.contains("point 0 has 2 numbers"), "{e}");
        assert!(err("").contains("has no [[surface]]"));
        assert!(
            err("[[spline]]\n").contains("unknown field"),
            "{}",
            err("[[spline]]\n")
        );
    }
}
