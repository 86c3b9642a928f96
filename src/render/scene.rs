//! The scene as plain data: what the course's text format and the JSON form
//! both describe.
//!
//! The text format is read by [`super::parse`]; the JSON form is this data
//! model through serde, field for field (see [`Scene::from_json`]). Vectors
//! are `[x, y, z]` arrays and colours `[r, g, b]`; a variant is written as
//! an object with one key, its snake_case name (`{"sphere": {…}}`). Nothing here is
//! validated: [`super::world::World::build`] checks the geometry and
//! reports what is wrong.
//!
//! ```
//! use rayproof::render::scene::{Object, Scene};
//! let json = r#"{
//!   "camera": {"orthographic": {"center": [0, 0, 10], "direction": [0, 0, -1], "up": [0, 1, 0], "size": 5}},
//!   "background": {"color": [0, 0, 0]},
//!   "materials": [{"diffuse_color": [1, 0, 0]}],
//!   "group": {"group": {"objects": [{"sphere": {"center": [0, 0, 0], "radius": 1, "material": 0}}]}}
//! }"#;
//! let scene = Scene::from_json(json).unwrap();
//! assert!(matches!(&scene.group, Object::Group { objects } if objects.len() == 1));
//! ```
//!
//! # Nesting
//!
//! Groups and transforms nest at most [`MAX_NESTING`] deep, in both forms:
//! the readers refuse deeper scenes with an error instead of recursing
//! until the stack overflows, and every scene they accept is written by
//! [`Scene::to_json`] as JSON that [`Scene::from_json`] reads back.

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// How deep groups and transforms may nest (the root group counts as 1):
/// both readers and [`super::world::World::build`] refuse deeper scenes.
///
/// Why 40: the JSON form spends up to three bracket levels per group
/// (`{"group": {"objects": [`), and serde_json guards its recursion at 127
/// levels. A scene nested `n` deep needs at most `3n + 5` levels (one for
/// the scene, three per group, four for the innermost polygon's vertex
/// list; a transform's rotation needs one less), so 40 is the deepest bound
/// at which every scene either reader accepts also reads back from the JSON
/// that `--to-json` writes, without lifting serde_json's stack guard. The
/// course's scenes nest a handful of levels.
pub const MAX_NESTING: usize = 40;

/// The deepest bracket nesting the JSON reader lets through to serde_json:
/// `3 · MAX_NESTING + 5` (see [`MAX_NESTING`]).
pub const MAX_JSON_DEPTH: usize = 3 * MAX_NESTING + 5;

/// Why a JSON scene was rejected.
#[derive(Debug, Error)]
pub enum JsonError {
    /// Not a scene in the JSON form (serde names line and column).
    #[error(transparent)]
    Syntax(#[from] serde_json::Error),
    /// Brackets nested deeper than any scene within [`MAX_NESTING`] needs;
    /// refused before parsing, so that parsing cannot exhaust the stack.
    #[error(
        "line {line} column {column}: brackets nested more than {MAX_JSON_DEPTH} deep: \
         nesting deeper than {MAX_NESTING} groups and transforms is refused"
    )]
    TooDeep {
        /// 1-based line of the bracket that goes too deep.
        line: usize,
        /// 1-based column (in characters) of that bracket.
        column: usize,
    },
    /// The scene nests groups and transforms deeper than [`MAX_NESTING`].
    #[error(
        "groups and transforms nested {depth} deep: nesting deeper than {MAX_NESTING} is refused"
    )]
    Nesting {
        /// How deep the scene nests.
        depth: usize,
    },
}

/// A 3-vector or colour.
pub type V3 = [f32; 3];

/// A whole scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scene {
    /// The camera.
    pub camera: Camera,
    /// Background colour and ambient light.
    #[serde(default)]
    pub background: Background,
    /// The lights; none means flat colour (no shading).
    #[serde(default)]
    pub lights: Vec<Light>,
    /// The materials, referred to by index.
    #[serde(default)]
    pub materials: Vec<Material>,
    /// The root object (the course's top-level `Group`).
    pub group: Object,
    /// Whether shadow rays are cast (the course's `-shadows` flag; either
    /// enables them).
    #[serde(default)]
    pub shadows: bool,
}

impl Scene {
    /// Reads the JSON form; scenes nested deeper than [`MAX_NESTING`] are
    /// refused (see there).
    ///
    /// ```
    /// use rayproof::render::scene::{JsonError, Scene};
    /// let deep = format!("{}{}", "[".repeat(100_000), "]".repeat(100_000));
    /// assert!(matches!(Scene::from_json(&deep), Err(JsonError::TooDeep { line: 1, column: 126 })));
    /// ```
    pub fn from_json(text: &str) -> Result<Scene, JsonError> {
        check_json_depth(text)?;
        let scene: Scene = serde_json::from_str(text)?;
        let depth = scene.group.nesting();
        if depth > MAX_NESTING {
            return Err(JsonError::Nesting { depth });
        }
        Ok(scene)
    }

    /// Writes the JSON form.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }
}

/// A camera. Directions need not be unit length; `up` need not be
/// perpendicular to `direction` (its perpendicular part is used).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Camera {
    /// Parallel rays along `direction` from an image plane of width `size`
    /// centred on `center`.
    Orthographic {
        /// Centre of the image plane.
        center: V3,
        /// View direction.
        direction: V3,
        /// Up vector.
        up: V3,
        /// Width of the image plane (height scales with the aspect ratio).
        size: f32,
    },
    /// Rays from `center` through an image plane of vertical field of view
    /// `angle` degrees.
    Perspective {
        /// The eye.
        center: V3,
        /// View direction.
        direction: V3,
        /// Up vector.
        up: V3,
        /// Vertical field of view, degrees.
        angle: f32,
    },
}

/// What a ray that hits nothing sees, and the ambient light.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Background {
    /// The background colour.
    #[serde(default)]
    pub color: V3,
    /// The ambient light (course: `ambientLight`), used only with lights.
    #[serde(default)]
    pub ambient_light: V3,
}

/// A light.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Light {
    /// Light from infinitely far away, travelling along `direction`.
    Directional {
        /// The direction the light travels.
        direction: V3,
        /// Its colour.
        color: V3,
    },
    /// Light from a point, attenuated by `1 / (a + b d + c d²)` at distance `d`.
    Point {
        /// Where it is.
        position: V3,
        /// Its colour.
        color: V3,
        /// `[a, b, c]`; the course's default is `[1, 0, 0]` (none).
        #[serde(default = "no_attenuation")]
        attenuation: V3,
    },
}

fn no_attenuation() -> V3 {
    [1.0, 0.0, 0.0]
}

/// A material: the course's `Material` (diffuse only) and `PhongMaterial`.
///
/// `transparent_color` and `index_of_refraction` are read and kept, but
/// refraction is not simulated.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Material {
    /// Diffuse colour (the flat colour when the scene has no lights).
    pub diffuse_color: V3,
    /// Specular colour; zero means no specular term is evaluated.
    #[serde(default)]
    pub specular_color: V3,
    /// Phong exponent.
    #[serde(default)]
    pub exponent: f32,
    /// Reflective colour; zero means no reflection ray is cast.
    #[serde(default)]
    pub reflective_color: V3,
    /// Transparent colour (read, not simulated).
    #[serde(default)]
    pub transparent_color: V3,
    /// Index of refraction (read, not simulated).
    #[serde(default = "one")]
    pub index_of_refraction: f32,
}

fn one() -> f32 {
    1.0
}

impl Material {
    /// A diffuse-only material.
    pub(crate) fn diffuse(color: V3) -> Self {
        Material {
            diffuse_color: color,
            specular_color: [0.0; 3],
            exponent: 0.0,
            reflective_color: [0.0; 3],
            transparent_color: [0.0; 3],
            index_of_refraction: 1.0,
        }
    }
}

/// An object of the scene tree. `material` is an index into
/// [`Scene::materials`] (the course's current `MaterialIndex`); `None`
/// means a white diffuse material.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Object {
    /// A list of objects.
    Group {
        /// The members, in scene order.
        objects: Vec<Object>,
    },
    /// A sphere surface.
    Sphere {
        /// Centre.
        center: V3,
        /// Radius.
        radius: f32,
        /// Material index.
        #[serde(default)]
        material: Option<usize>,
    },
    /// The infinite plane `normal · P = offset`.
    Plane {
        /// Normal.
        normal: V3,
        /// Offset.
        offset: f32,
        /// Material index.
        #[serde(default)]
        material: Option<usize>,
    },
    /// A triangle.
    Triangle {
        /// `vertex0, vertex1, vertex2`.
        vertices: [V3; 3],
        /// Material index.
        #[serde(default)]
        material: Option<usize>,
    },
    /// A planar polygon (intersected by the `ray_polygon` test, crossing rule).
    Polygon {
        /// The vertices in order.
        vertices: Vec<V3>,
        /// Material index.
        #[serde(default)]
        material: Option<usize>,
    },
    /// A solid axis-aligned box (intersected by the slab test).
    Box {
        /// Lower corner.
        min: V3,
        /// Upper corner.
        max: V3,
        /// Material index.
        #[serde(default)]
        material: Option<usize>,
    },
    /// A triangle mesh read from a Wavefront OBJ file (course:
    /// `TriangleMesh { obj_file … }`), relative to the scene file's folder.
    Mesh {
        /// The OBJ file.
        obj_file: String,
        /// Material index.
        #[serde(default)]
        material: Option<usize>,
    },
    /// An object under an affine transform.
    Transform {
        /// The transforms as written; the first is applied last (outermost).
        ops: Vec<TransformOp>,
        /// The transformed object.
        object: Box<Object>,
    },
}

impl Object {
    /// How deep groups and transforms nest in this object: 0 for a
    /// primitive, 1 for a group of primitives. Computed without recursion,
    /// so any depth can be measured.
    pub fn nesting(&self) -> usize {
        let mut deepest = 0;
        let mut stack = vec![(self, 0)];
        while let Some((object, depth)) = stack.pop() {
            match object {
                Object::Group { objects } => {
                    deepest = deepest.max(depth + 1);
                    stack.extend(objects.iter().map(|o| (o, depth + 1)));
                }
                Object::Transform { object, .. } => {
                    deepest = deepest.max(depth + 1);
                    stack.push((object, depth + 1));
                }
                _ => {}
            }
        }
        deepest
    }
}

/// Refuses JSON whose brackets nest deeper than [`MAX_JSON_DEPTH`]: a scan
/// of the bytes that skips strings, so that serde_json (which recurses per
/// bracket) only ever sees depths the scene format can use.
fn check_json_depth(text: &str) -> Result<(), JsonError> {
    let (mut depth, mut line, mut column) = (0usize, 1, 0);
    let (mut in_string, mut escaped) = (false, false);
    for c in text.chars() {
        column += 1;
        if in_string {
            if escaped {
                escaped = false;
            } else if c == '\\' {
                escaped = true;
            } else if c == '"' {
                in_string = false;
            }
            continue;
        }
        match c {
            '"' => in_string = true,
            '{' | '[' => {
                depth += 1;
                if depth > MAX_JSON_DEPTH {
                    return Err(JsonError::TooDeep { line, column });
                }
            }
            '}' | ']' => depth = depth.saturating_sub(1),
            '\n' => {
                line += 1;
                column = 0;
            }
            _ => {}
        }
    }
    Ok(())
}

/// One transform of a `Transform { … }` block.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TransformOp {
    /// Translation.
    Translate(V3),
    /// Per-axis scale.
    Scale(V3),
    /// Uniform scale.
    UniformScale(f32),
    /// Rotation about x, degrees.
    XRotate(f32),
    /// Rotation about y, degrees.
    YRotate(f32),
    /// Rotation about z, degrees.
    ZRotate(f32),
    /// Rotation about an axis, degrees.
    Rotate {
        /// The axis.
        axis: V3,
        /// The angle, degrees.
        degrees: f32,
    },
    /// A 4×4 matrix, row-major as written (the last row should be `0 0 0 1`).
    Matrix([f32; 16]),
}
