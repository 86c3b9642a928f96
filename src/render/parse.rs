//! The course's scene text format: a tokenizer that keeps line numbers and
//! a recursive-descent parser into [`Scene`].
//!
//! # Grammar
//!
//! Tokens are separated by white space; `{` and `}` are tokens of their own
//! even when written against a word; `#` starts a comment to the end of the
//! line. Top-level blocks may come in any order, each at most once; a camera
//! and a `Group` are required.
//!
//! ```text
//! OrthographicCamera { center V direction V up V size F }
//! PerspectiveCamera  { center V direction V up V angle F }      # degrees
//! Background { color V ambientLight V }                         # both optional
//! Lights { numLights N  (DirectionalLight { direction V color V }
//!                      | PointLight { position V color V attenuation F F F }) ×N }
//! Materials { numMaterials N  (Material { diffuseColor V }
//!          | PhongMaterial { diffuseColor V specularColor V exponent F
//!                            reflectiveColor V transparentColor V indexOfRefraction F }) ×N }
//! Group { numObjects N  ([MaterialIndex I] Object) ×N }
//! Object := Group | Sphere { center V radius F } | Plane { normal V offset F }
//!         | Triangle { vertex0 V vertex1 V vertex2 V } | TriangleMesh { obj_file PATH }
//!         | Polygon { numVertices N (vertex V) ×N } | Box { min V max V }
//!         | Transform { (Translate V | Scale V | UniformScale F | XRotate F | YRotate F
//!                       | ZRotate F | Rotate { V F } | Matrix { F ×16 })* Object }
//! ```
//!
//! Inside a block the fields may come in any order; missing optional fields
//! take the course's defaults. `Polygon` and `Box` are this crate's
//! additions. `MaterialIndex` sets the material of every following object,
//! in nested groups too, until the next `MaterialIndex` (the course's
//! "current material"). Groups and transforms nest at most
//! [`MAX_NESTING`] deep: the parser recurses once per level, and refuses
//! the block that would go deeper instead of exhausting the stack. Every
//! error names the line, the token found and what was expected.
//!
//! ```
//! use rayproof::render::parse::{parse_scene, ParseError};
//! let scene = parse_scene("OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 size 5 }\n\
//!     Group { numObjects 1 Sphere { center 0 0 0 radius 1 } }").unwrap();
//! assert!(scene.lights.is_empty());
//! let err = parse_scene("Group {\n numObjects 1\n Sphere { center 0 0 zero radius 1 } }").unwrap_err();
//! assert_eq!(err.line(), 3);
//! assert_eq!(err.to_string(), "line 3: expected a number (Sphere center), found `zero`");
//! ```

use super::scene::{
    Background, Camera, Light, MAX_NESTING, Material, Object, Scene, TransformOp, V3,
};
use thiserror::Error;

/// Why a scene text was rejected. Every variant names a line (1-based).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ParseError {
    /// A token other than the one the grammar needs here.
    #[error("line {line}: expected {expected}, found `{found}`")]
    Unexpected {
        /// Line of the token.
        line: usize,
        /// The token found.
        found: String,
        /// What the grammar needs.
        expected: String,
    },
    /// The text ended where the grammar needs more.
    #[error("line {line}: expected {expected}, found the end of the file")]
    Eof {
        /// The last line of the text.
        line: usize,
        /// What the grammar needs.
        expected: String,
    },
    /// A block names a field twice, or a top-level block appears twice.
    #[error("line {line}: `{name}` given twice")]
    Duplicate {
        /// Line of the second occurrence.
        line: usize,
        /// The field or block.
        name: String,
    },
    /// A block lacks a required field.
    #[error("line {line}: `{block}` needs `{field}` before `}}`")]
    Missing {
        /// Line of the closing brace.
        line: usize,
        /// The block.
        block: String,
        /// The missing field.
        field: String,
    },
    /// A `MaterialIndex` names a material that `Materials` does not define.
    #[error(
        "line {line}: MaterialIndex {index} is out of range: the scene defines {count} materials"
    )]
    BadMaterial {
        /// Line of the `MaterialIndex`.
        line: usize,
        /// The index given.
        index: usize,
        /// How many materials there are.
        count: usize,
    },
    /// A `Group` or `Transform` nested deeper than [`MAX_NESTING`].
    #[error("line {line}: `{block}` nested deeper than {MAX_NESTING} groups and transforms")]
    TooDeep {
        /// Line of the block that goes too deep.
        line: usize,
        /// `Group` or `Transform`.
        block: String,
    },
}

impl ParseError {
    /// The line the error names.
    pub fn line(&self) -> usize {
        match self {
            ParseError::Unexpected { line, .. }
            | ParseError::Eof { line, .. }
            | ParseError::Duplicate { line, .. }
            | ParseError::Missing { line, .. }
            | ParseError::BadMaterial { line, .. }
            | ParseError::TooDeep { line, .. } => *line,
        }
    }
}

/// A token and the line it is on.
#[derive(Debug, Clone, PartialEq)]
pub struct Token<'a> {
    /// The text.
    pub text: &'a str,
    /// 1-based line.
    pub line: usize,
}

/// Splits `text` into tokens: white space separates, `{`/`}` stand alone,
/// `#` comments to the end of the line.
pub(crate) fn tokenize(text: &str) -> Vec<Token<'_>> {
    let mut tokens = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("");
        for word in line.split_whitespace() {
            let mut rest = word;
            while !rest.is_empty() {
                let cut = rest.find(['{', '}']).unwrap_or(rest.len());
                let (head, tail) = if cut == 0 {
                    rest.split_at(1)
                } else {
                    rest.split_at(cut)
                };
                tokens.push(Token {
                    text: head,
                    line: i + 1,
                });
                rest = tail;
            }
        }
    }
    tokens
}

/// Parses the course's scene text format.
pub fn parse_scene(text: &str) -> Result<Scene, ParseError> {
    let tokens = tokenize(text);
    let last_line = text.lines().count().max(1);
    let mut p = Parser {
        tokens,
        pos: 0,
        last_line,
        material: None,
        material_uses: Vec::new(),
        depth: 0,
    };
    p.scene()
}

struct Parser<'a> {
    tokens: Vec<Token<'a>>,
    pos: usize,
    last_line: usize,
    /// The current `MaterialIndex`.
    material: Option<usize>,
    /// Every `MaterialIndex` given: line and index, checked at the end.
    material_uses: Vec<(usize, usize)>,
    /// How many groups and transforms enclose the current position.
    depth: usize,
}

impl<'a> Parser<'a> {
    fn peek(&self) -> Option<&Token<'a>> {
        self.tokens.get(self.pos)
    }

    fn next(&mut self, expected: &str) -> Result<Token<'a>, ParseError> {
        match self.tokens.get(self.pos) {
            Some(t) => {
                self.pos += 1;
                Ok(t.clone())
            }
            None => Err(ParseError::Eof {
                line: self.last_line,
                expected: expected.to_string(),
            }),
        }
    }

    fn unexpected(t: &Token<'_>, expected: &str) -> ParseError {
        ParseError::Unexpected {
            line: t.line,
            found: t.text.to_string(),
            expected: expected.to_string(),
        }
    }

    fn expect(&mut self, text: &str, context: &str) -> Result<Token<'a>, ParseError> {
        let expected = format!("`{text}` {context}");
        let t = self.next(&expected)?;
        if t.text == text {
            Ok(t)
        } else {
            Err(Self::unexpected(&t, &expected))
        }
    }

    fn open(&mut self, block: &str) -> Result<(), ParseError> {
        self.expect("{", &format!("after `{block}`")).map(|_| ())
    }

    fn float(&mut self, what: &str) -> Result<f32, ParseError> {
        let expected = format!("a number ({what})");
        let t = self.next(&expected)?;
        match t.text.parse::<f32>() {
            Ok(x) if x.is_finite() => Ok(x),
            _ => Err(Self::unexpected(&t, &expected)),
        }
    }

    fn vec3(&mut self, what: &str) -> Result<V3, ParseError> {
        Ok([self.float(what)?, self.float(what)?, self.float(what)?])
    }

    fn count(&mut self, what: &str) -> Result<usize, ParseError> {
        let expected = format!("a whole number ({what})");
        let t = self.next(&expected)?;
        t.text
            .parse::<usize>()
            .map_err(|_| Self::unexpected(&t, &expected))
    }

    /// Reads a block of named fields up to `}`: `field(name, parser)`
    /// handles one field and returns false for an unknown name.
    fn fields(
        &mut self,
        block: &str,
        names: &[&str],
        mut field: impl FnMut(&mut Self, &str) -> Result<(), ParseError>,
    ) -> Result<usize, ParseError> {
        let expected = format!("one of {} or `}}` in `{block}`", quote_list(names));
        let mut seen: Vec<&str> = Vec::new();
        loop {
            let t = self.next(&expected)?;
            if t.text == "}" {
                return Ok(t.line);
            }
            let Some(name) = names.iter().find(|n| **n == t.text) else {
                return Err(Self::unexpected(&t, &expected));
            };
            if seen.contains(name) {
                return Err(ParseError::Duplicate {
                    line: t.line,
                    name: t.text.to_string(),
                });
            }
            seen.push(name);
            field(self, name)?;
        }
    }

    fn scene(&mut self) -> Result<Scene, ParseError> {
        let mut camera = None;
        let mut background = None;
        let mut lights = None;
        let mut materials: Option<Vec<Material>> = None;
        let mut group = None;
        const TOP: [&str; 6] = [
            "OrthographicCamera",
            "PerspectiveCamera",
            "Background",
            "Lights",
            "Materials",
            "Group",
        ];
        let expected = format!("one of {}", quote_list(&TOP));
        while let Some(t) = self.peek().cloned() {
            self.pos += 1;
            let duplicate = || ParseError::Duplicate {
                line: t.line,
                name: t.text.to_string(),
            };
            match t.text {
                "OrthographicCamera" | "PerspectiveCamera" => {
                    if camera.is_some() {
                        return Err(duplicate());
                    }
                    camera = Some(self.camera(t.text)?);
                }
                "Background" => {
                    if background.is_some() {
                        return Err(duplicate());
                    }
                    background = Some(self.background()?);
                }
                "Lights" => {
                    if lights.is_some() {
                        return Err(duplicate());
                    }
                    lights = Some(self.lights()?);
                }
                "Materials" => {
                    if materials.is_some() {
                        return Err(duplicate());
                    }
                    materials = Some(self.materials()?);
                }
                "Group" => {
                    if group.is_some() {
                        return Err(duplicate());
                    }
                    group = Some(self.nested(&t, Self::group)?);
                }
                _ => return Err(Self::unexpected(&t, &expected)),
            }
        }
        let camera = camera.ok_or_else(|| ParseError::Eof {
            line: self.last_line,
            expected: "a camera (`OrthographicCamera` or `PerspectiveCamera`)".into(),
        })?;
        let group = group.ok_or_else(|| ParseError::Eof {
            line: self.last_line,
            expected: "a `Group`".into(),
        })?;
        let materials = materials.unwrap_or_default();
        for &(line, index) in &self.material_uses {
            if index >= materials.len() {
                return Err(ParseError::BadMaterial {
                    line,
                    index,
                    count: materials.len(),
                });
            }
        }
        Ok(Scene {
            camera,
            background: background.unwrap_or_default(),
            lights: lights.unwrap_or_default(),
            materials,
            group,
            shadows: false,
        })
    }

    fn camera(&mut self, kind: &str) -> Result<Camera, ParseError> {
        self.open(kind)?;
        let last = if kind == "PerspectiveCamera" {
            "angle"
        } else {
            "size"
        };
        let names = ["center", "direction", "up", last];
        let (mut center, mut direction, mut up, mut extent) = (None, None, None, None);
        let close = self.fields(kind, &names, |p, name| {
            let what = format!("{kind} {name}");
            match name {
                "center" => center = Some(p.vec3(&what)?),
                "direction" => direction = Some(p.vec3(&what)?),
                "up" => up = Some(p.vec3(&what)?),
                _ => extent = Some(p.float(&what)?),
            }
            Ok(())
        })?;
        let need = |v: Option<V3>, field: &str| {
            v.ok_or_else(|| ParseError::Missing {
                line: close,
                block: kind.into(),
                field: field.into(),
            })
        };
        let (center, direction, up) = (
            need(center, "center")?,
            need(direction, "direction")?,
            need(up, "up")?,
        );
        let extent = extent.ok_or_else(|| ParseError::Missing {
            line: close,
            block: kind.into(),
            field: last.into(),
        })?;
        Ok(if kind == "PerspectiveCamera" {
            Camera::Perspective {
                center,
                direction,
                up,
                angle: extent,
            }
        } else {
            Camera::Orthographic {
                center,
                direction,
                up,
                size: extent,
            }
        })
    }

    fn background(&mut self) -> Result<Background, ParseError> {
        self.open("Background")?;
        let mut b = Background::default();
        self.fields("Background", &["color", "ambientLight"], |p, name| {
            let v = p.vec3(&format!("Background {name}"))?;
            if name == "color" {
                b.color = v;
            } else {
                b.ambient_light = v;
            }
            Ok(())
        })?;
        Ok(b)
    }

    /// `{ numX N` then `N` items, each parsed by `item`, then `}`.
    fn counted<T>(
        &mut self,
        block: &str,
        count_name: &str,
        mut item: impl FnMut(&mut Self, usize, usize) -> Result<T, ParseError>,
    ) -> Result<Vec<T>, ParseError> {
        self.open(block)?;
        self.expect(count_name, &format!("at the start of `{block}`"))?;
        let n = self.count(count_name)?;
        let mut items = Vec::with_capacity(n.min(1 << 16));
        for i in 0..n {
            items.push(item(self, i, n)?);
        }
        self.expect(
            "}",
            &format!("after the {n} items of `{block}` ({count_name} {n})"),
        )?;
        Ok(items)
    }

    fn lights(&mut self) -> Result<Vec<Light>, ParseError> {
        self.counted("Lights", "numLights", |p, i, n| {
            let expected = format!(
                "`DirectionalLight` or `PointLight` (light {} of {n})",
                i + 1
            );
            let t = p.next(&expected)?;
            match t.text {
                "DirectionalLight" => {
                    p.open(t.text)?;
                    let (mut direction, mut color) = (None, None);
                    let close = p.fields(t.text, &["direction", "color"], |p, name| {
                        let v = p.vec3(&format!("DirectionalLight {name}"))?;
                        if name == "direction" {
                            direction = Some(v);
                        } else {
                            color = Some(v);
                        }
                        Ok(())
                    })?;
                    let direction = direction.ok_or_else(|| missing(close, t.text, "direction"))?;
                    Ok(Light::Directional {
                        direction,
                        color: color.unwrap_or([1.0; 3]),
                    })
                }
                "PointLight" => {
                    p.open(t.text)?;
                    let (mut position, mut color, mut attenuation) = (None, None, None);
                    let close =
                        p.fields(t.text, &["position", "color", "attenuation"], |p, name| {
                            let v = p.vec3(&format!("PointLight {name}"))?;
                            match name {
                                "position" => position = Some(v),
                                "color" => color = Some(v),
                                _ => attenuation = Some(v),
                            }
                            Ok(())
                        })?;
                    let position = position.ok_or_else(|| missing(close, t.text, "position"))?;
                    Ok(Light::Point {
                        position,
                        color: color.unwrap_or([1.0; 3]),
                        attenuation: attenuation.unwrap_or([1.0, 0.0, 0.0]),
                    })
                }
                _ => Err(Self::unexpected(&t, &expected)),
            }
        })
    }

    fn materials(&mut self) -> Result<Vec<Material>, ParseError> {
        self.counted("Materials", "numMaterials", |p, i, n| {
            let expected = format!("`Material` or `PhongMaterial` (material {} of {n})", i + 1);
            let t = p.next(&expected)?;
            if t.text != "Material" && t.text != "PhongMaterial" {
                return Err(Self::unexpected(&t, &expected));
            }
            p.open(t.text)?;
            let mut m = Material::diffuse([1.0; 3]);
            let names = [
                "diffuseColor",
                "specularColor",
                "exponent",
                "reflectiveColor",
                "transparentColor",
                "indexOfRefraction",
            ];
            p.fields(t.text, &names, |p, name| {
                let what = format!("{} {name}", t.text);
                match name {
                    "diffuseColor" => m.diffuse_color = p.vec3(&what)?,
                    "specularColor" => m.specular_color = p.vec3(&what)?,
                    "exponent" => m.exponent = p.float(&what)?,
                    "reflectiveColor" => m.reflective_color = p.vec3(&what)?,
                    "transparentColor" => m.transparent_color = p.vec3(&what)?,
                    _ => m.index_of_refraction = p.float(&what)?,
                }
                Ok(())
            })?;
            Ok(m)
        })
    }

    /// Parses the group or transform that `t` starts one level deeper,
    /// refusing it past [`MAX_NESTING`]: each level is a few frames of
    /// recursion, and the bound keeps them well inside any thread's stack.
    fn nested(
        &mut self,
        t: &Token<'a>,
        block: fn(&mut Self) -> Result<Object, ParseError>,
    ) -> Result<Object, ParseError> {
        if self.depth >= MAX_NESTING {
            return Err(ParseError::TooDeep {
                line: t.line,
                block: t.text.to_string(),
            });
        }
        self.depth += 1;
        let object = block(self);
        self.depth -= 1;
        object
    }

    fn group(&mut self) -> Result<Object, ParseError> {
        let objects = self.counted("Group", "numObjects", |p, i, n| {
            let what = format!("an object (object {} of {n}) or `MaterialIndex`", i + 1);
            let mut t = p.next(&what)?;
            if t.text == "MaterialIndex" {
                let index = p.count("MaterialIndex")?;
                p.material_uses.push((t.line, index));
                p.material = Some(index);
                t = p.next(&format!("an object (object {} of {n})", i + 1))?;
            }
            p.object(&t, &format!("an object (object {} of {n})", i + 1))
        })?;
        Ok(Object::Group { objects })
    }

    fn object(&mut self, t: &Token<'a>, expected: &str) -> Result<Object, ParseError> {
        let material = self.material;
        match t.text {
            "Group" => self.nested(t, Self::group),
            "Sphere" => {
                self.open("Sphere")?;
                let (mut center, mut radius) = (None, None);
                let close = self.fields("Sphere", &["center", "radius"], |p, name| {
                    if name == "center" {
                        center = Some(p.vec3("Sphere center")?);
                    } else {
                        radius = Some(p.float("Sphere radius")?);
                    }
                    Ok(())
                })?;
                Ok(Object::Sphere {
                    center: center.ok_or_else(|| missing(close, "Sphere", "center"))?,
                    radius: radius.ok_or_else(|| missing(close, "Sphere", "radius"))?,
                    material,
                })
            }
            "Plane" => {
                self.open("Plane")?;
                let (mut normal, mut offset) = (None, None);
                let close = self.fields("Plane", &["normal", "offset"], |p, name| {
                    if name == "normal" {
                        normal = Some(p.vec3("Plane normal")?);
                    } else {
                        offset = Some(p.float("Plane offset")?);
                    }
                    Ok(())
                })?;
                Ok(Object::Plane {
                    normal: normal.ok_or_else(|| missing(close, "Plane", "normal"))?,
                    offset: offset.unwrap_or(0.0),
                    material,
                })
            }
            "Triangle" => {
                self.open("Triangle")?;
                let mut v: [Option<V3>; 3] = [None; 3];
                let close =
                    self.fields("Triangle", &["vertex0", "vertex1", "vertex2"], |p, name| {
                        let k = usize::from(name.as_bytes()[6] - b'0');
                        v[k] = Some(p.vec3(&format!("Triangle {name}"))?);
                        Ok(())
                    })?;
                let get = |k: usize| {
                    v[k].ok_or_else(|| missing(close, "Triangle", &format!("vertex{k}")))
                };
                Ok(Object::Triangle {
                    vertices: [get(0)?, get(1)?, get(2)?],
                    material,
                })
            }
            "TriangleMesh" => {
                self.open("TriangleMesh")?;
                let mut file = None;
                let close = self.fields("TriangleMesh", &["obj_file"], |p, _| {
                    file = Some(
                        p.next("a file name (TriangleMesh obj_file)")?
                            .text
                            .to_string(),
                    );
                    Ok(())
                })?;
                Ok(Object::Mesh {
                    obj_file: file.ok_or_else(|| missing(close, "TriangleMesh", "obj_file"))?,
                    material,
                })
            }
            "Polygon" => {
                self.open("Polygon")?;
                self.expect("numVertices", "at the start of `Polygon`")?;
                let n = self.count("numVertices")?;
                let mut vertices = Vec::with_capacity(n.min(1 << 16));
                for i in 0..n {
                    self.expect("vertex", &format!("(vertex {} of {n} of `Polygon`)", i + 1))?;
                    vertices.push(self.vec3("Polygon vertex")?);
                }
                self.expect("}", &format!("after the {n} vertices of `Polygon`"))?;
                Ok(Object::Polygon { vertices, material })
            }
            "Box" => {
                self.open("Box")?;
                let (mut min, mut max) = (None, None);
                let close = self.fields("Box", &["min", "max"], |p, name| {
                    let v = p.vec3(&format!("Box {name}"))?;
                    if name == "min" {
                        min = Some(v);
                    } else {
                        max = Some(v);
                    }
                    Ok(())
                })?;
                Ok(Object::Box {
                    min: min.ok_or_else(|| missing(close, "Box", "min"))?,
                    max: max.ok_or_else(|| missing(close, "Box", "max"))?,
                    material,
                })
            }
            "Transform" => self.nested(t, Self::transform),
            _ => Err(Self::unexpected(
                t,
                &format!("{expected}: one of {}", quote_list(&OBJECTS)),
            )),
        }
    }

    fn transform(&mut self) -> Result<Object, ParseError> {
        self.open("Transform")?;
        let mut ops = Vec::new();
        let expected = format!("a transform ({}) or an object", quote_list(&TRANSFORMS));
        loop {
            let t = self.next(&expected)?;
            let op = match t.text {
                "Translate" => TransformOp::Translate(self.vec3("Translate")?),
                "Scale" => TransformOp::Scale(self.vec3("Scale")?),
                "UniformScale" => TransformOp::UniformScale(self.float("UniformScale")?),
                "XRotate" => TransformOp::XRotate(self.float("XRotate degrees")?),
                "YRotate" => TransformOp::YRotate(self.float("YRotate degrees")?),
                "ZRotate" => TransformOp::ZRotate(self.float("ZRotate degrees")?),
                "Rotate" => {
                    self.open("Rotate")?;
                    let axis = self.vec3("Rotate axis")?;
                    let degrees = self.float("Rotate degrees")?;
                    self.expect("}", "after `Rotate { x y z degrees`")?;
                    TransformOp::Rotate { axis, degrees }
                }
                "Matrix" => {
                    self.open("Matrix")?;
                    let mut m = [0.0; 16];
                    for (k, x) in m.iter_mut().enumerate() {
                        *x = self.float(&format!("Matrix entry {} of 16", k + 1))?;
                    }
                    self.expect("}", "after the 16 entries of `Matrix`")?;
                    TransformOp::Matrix(m)
                }
                _ if OBJECTS.contains(&t.text) => {
                    let object = self.object(&t, &expected)?;
                    self.expect("}", "after the object of `Transform`")?;
                    return Ok(Object::Transform {
                        ops,
                        object: Box::new(object),
                    });
                }
                _ => return Err(Self::unexpected(&t, &expected)),
            };
            ops.push(op);
        }
    }
}

const OBJECTS: [&str; 8] = [
    "Group",
    "Sphere",
    "Plane",
    "Triangle",
    "TriangleMesh",
    "Polygon",
    "Box",
    "Transform",
];
const TRANSFORMS: [&str; 8] = [
    "Translate",
    "Scale",
    "UniformScale",
    "XRotate",
    "YRotate",
    "ZRotate",
    "Rotate",
    "Matrix",
];

fn missing(line: usize, block: &str, field: &str) -> ParseError {
    ParseError::Missing {
        line,
        block: block.into(),
        field: field.into(),
    }
}

fn quote_list(names: &[&str]) -> String {
    names
        .iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn braces_written_against_words_are_tokens_of_their_own_and_comments_are_skipped() {
        let t: Vec<_> = tokenize("Sphere{center 1 2 3 # note }\n}")
            .into_iter()
            .map(|t| (t.text, t.line))
            .collect();
        assert_eq!(
            t,
            [
                ("Sphere", 1),
                ("{", 1),
                ("center", 1),
                ("1", 1),
                ("2", 1),
                ("3", 1),
                ("}", 2)
            ]
        );
    }

    #[test]
    fn material_index_carries_into_nested_groups_and_transforms() {
        let s = parse_scene(
            "OrthographicCamera { center 0 0 1 direction 0 0 -1 up 0 1 0 size 1 }
             Materials { numMaterials 2 Material { diffuseColor 1 0 0 } Material { diffuseColor 0 1 0 } }
             Group { numObjects 2 MaterialIndex 1
               Group { numObjects 1 Sphere { center 0 0 0 radius 1 } }
               Transform { Translate 1 0 0 Sphere { center 0 0 0 radius 1 } } }",
        )
        .unwrap();
        let Object::Group { objects } = &s.group else {
            panic!()
        };
        let Object::Group { objects: inner } = &objects[0] else {
            panic!()
        };
        assert!(matches!(
            inner[0],
            Object::Sphere {
                material: Some(1),
                ..
            }
        ));
        let Object::Transform { object, ops } = &objects[1] else {
            panic!()
        };
        assert_eq!(ops, &[TransformOp::Translate([1.0, 0.0, 0.0])]);
        assert!(matches!(
            **object,
            Object::Sphere {
                material: Some(1),
                ..
            }
        ));
    }
}
