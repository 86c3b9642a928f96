//! The scene ray caster: snapshots of the shipped scenes in f32 and exact,
//! effects computed only on demand, the exact closest-hit rule, the edge
//! scene's holes, the scene parser's errors, and the course command line.

use rayproof::render::image::diff;
use rayproof::render::parse::{ParseError, parse_scene};
use rayproof::render::scene::Scene;
use rayproof::render::trace::{Arith, Stats, TriangleTest};
use rayproof::render::world::{Bvh, World};
use rayproof::render::{Options, Render, load, render};
use std::path::{Path, PathBuf};

fn scene_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(name)
}

fn world(name: &str) -> World {
    load(&scene_path(name)).unwrap_or_else(|e| panic!("{e}"))
}

fn world_of(text: &str) -> World {
    World::build(&parse_scene(text).unwrap(), Path::new(".")).unwrap()
}

fn opts(size: u32, arith: Arith, triangle: TriangleTest) -> Options {
    Options {
        arith,
        triangle,
        ..Options::new(size, size)
    }
}

/// What a snapshot records of a render: the colour image's hash, a coarse
/// picture of it, and the work counts.
#[derive(serde::Serialize)]
struct Snapshot {
    scene: &'static str,
    arith: &'static str,
    size: u32,
    color_hash: String,
    picture: Vec<String>,
    stats: Stats,
}

fn snapshot(scene: &'static str, r: &Render, arith: Arith, size: u32, cell: u32) -> Snapshot {
    let color = r.color.as_ref().unwrap();
    Snapshot {
        scene,
        arith: arith.name(),
        size,
        color_hash: color.hash(),
        picture: color.ascii(cell),
        stats: r.stats,
    }
}

// ---------------------------------------------------------------- snapshots

#[test]
fn the_spheres_scene_renders_to_its_snapshot_in_f32_and_exact() {
    let w = world("spheres.txt");
    for arith in [Arith::F32, Arith::Exact] {
        let r = render(&w, &opts(32, arith, TriangleTest::Barycentric));
        insta::assert_json_snapshot!(
            format!("spheres_{}", arith.name()),
            snapshot("spheres", &r, arith, 32, 2)
        );
    }
}

#[test]
fn the_lit_scene_renders_to_its_snapshot_in_f32_and_exact() {
    let w = world("lit.txt");
    for arith in [Arith::F32, Arith::Exact] {
        let o = Options {
            shadows: true,
            ..opts(32, arith, TriangleTest::Barycentric)
        };
        let r = render(&w, &o);
        insta::assert_json_snapshot!(
            format!("lit_{}", arith.name()),
            snapshot("lit", &r, arith, 32, 2)
        );
    }
}

#[test]
fn the_edge_scene_renders_to_its_snapshot_in_f32_and_exact_with_both_triangle_tests() {
    let w = world("edges.txt");
    for triangle in TriangleTest::ALL {
        for arith in [Arith::F32, Arith::Exact] {
            if arith == Arith::Exact
                && matches!(
                    triangle,
                    TriangleTest::MollerTrumbore | TriangleTest::Watertight
                )
            {
                // The exact image does not depend on the f32 test.
                continue;
            }
            let r = render(&w, &opts(128, arith, triangle));
            insta::assert_json_snapshot!(
                format!("edges_{}_{}", triangle.name(), arith.name()),
                snapshot("edges", &r, arith, 128, 8)
            );
        }
    }
}

#[test]
fn the_mesh_scene_renders_to_its_snapshot_in_f32_and_exact() {
    let w = world("mesh.txt");
    assert!(
        w.prims.len() >= 10_000,
        "the mesh has {} triangles",
        w.prims.len()
    );
    for arith in [Arith::F32, Arith::Exact] {
        let r = render(&w, &opts(40, arith, TriangleTest::Barycentric));
        insta::assert_json_snapshot!(
            format!("mesh_{}", arith.name()),
            snapshot("mesh", &r, arith, 40, 2)
        );
    }
}

// ------------------------------------------------------- effects on demand

#[test]
fn a_depth_only_render_does_no_shading_work_and_computes_no_normals() {
    for name in ["spheres.txt", "lit.txt"] {
        let w = world(name);
        let o = Options {
            color: false,
            depth: Some((8.0, 11.0)),
            shadows: true,
            ..opts(24, Arith::F32, TriangleTest::Barycentric)
        };
        let r = render(&w, &o);
        let s = r.stats;
        assert_eq!(s.shading(), 0, "{name}: {s}");
        assert_eq!(
            (s.normals, s.shadow_rays, s.reflection_rays),
            (0, 0, 0),
            "{name}: {s}"
        );
        assert!(s.primary_hits > 0);
        assert_eq!(s.depth, s.primary_hits);
        assert!(r.color.is_none() && r.normals.is_none());
    }
}

#[test]
fn the_depth_image_is_brighter_where_the_surface_is_closer() {
    let r = render(
        &world("spheres.txt"),
        &Options {
            color: false,
            depth: Some((8.0, 11.0)),
            ..opts(32, Arith::F32, TriangleTest::Barycentric)
        },
    );
    let d = r.depth.unwrap();
    // The big sphere's centre (t = 9) versus a corner pixel (background).
    let centre = d.pixels[16 * 32 + 16][0];
    assert!((centre - 2.0 / 3.0).abs() < 0.02, "{centre}");
    assert_eq!(d.pixels[0], [0.0; 3]);
    // A front sphere (z = 1, t = 8.25) is brighter than a back one (z = -1, t = 10.25).
    let front = d.pixels[12 * 32 + 22][0];
    let back = d.pixels[12 * 32 + 9][0];
    assert!(front > back, "{front} {back}");
}

#[test]
fn a_scene_without_lights_is_flat_coloured_and_computes_no_normals() {
    let r = render(
        &world("spheres.txt"),
        &opts(24, Arith::Exact, TriangleTest::Barycentric),
    );
    let s = r.stats;
    assert_eq!(s.flat, s.primary_hits);
    assert_eq!((s.ambient, s.diffuse, s.specular, s.normals), (0, 0, 0, 0));
    let with_normals = render(
        &world("spheres.txt"),
        &Options {
            normals: true,
            ..opts(24, Arith::Exact, TriangleTest::Barycentric)
        },
    );
    assert_eq!(with_normals.stats.normals, s.primary_hits);
}

#[test]
fn shadow_rays_are_cast_only_when_shadows_are_enabled() {
    let mut w = world("lit.txt");
    let off = render(&w, &opts(24, Arith::F32, TriangleTest::Barycentric)).stats;
    assert_eq!(off.shadow_rays, 0);
    let on = render(
        &w,
        &Options {
            shadows: true,
            ..opts(24, Arith::F32, TriangleTest::Barycentric)
        },
    )
    .stats;
    assert!(on.shadow_rays > 0);
    // Enabling them in the scene itself does the same.
    w.shadows = true;
    let scene_on = render(&w, &opts(24, Arith::F32, TriangleTest::Barycentric)).stats;
    assert_eq!(scene_on.shadow_rays, on.shadow_rays);
    // Each shadow ray is one (hit, light) pair that faces the light.
    assert!(on.shadow_rays <= on.ambient * 2);
}

#[test]
fn diffuse_and_specular_terms_are_evaluated_only_for_materials_that_have_them() {
    let scene = |material: &str| {
        world_of(&format!(
            "OrthographicCamera {{ center 0 0 10 direction 0 0 -1 up 0 1 0 size 4 }}
             Lights {{ numLights 1 DirectionalLight {{ direction 0 0 -1 color 1 1 1 }} }}
             Materials {{ numMaterials 1 {material} }}
             Group {{ numObjects 1 MaterialIndex 0 Sphere {{ center 0 0 0 radius 1 }} }}"
        ))
    };
    let o = opts(16, Arith::F32, TriangleTest::Barycentric);
    let diffuse = render(&scene("Material { diffuseColor 1 0 0 }"), &o).stats;
    assert!(diffuse.diffuse > 0);
    assert_eq!(diffuse.specular, 0);
    assert_eq!(diffuse.ambient, diffuse.primary_hits);
    let shiny = render(
        &scene("PhongMaterial { diffuseColor 0 0 0 specularColor 1 1 1 exponent 10 }"),
        &o,
    )
    .stats;
    assert_eq!(shiny.diffuse, 0);
    assert_eq!(shiny.specular, diffuse.diffuse);
    assert_eq!(shiny.reflection_rays, 0);
}

#[test]
fn reflection_rays_are_cast_only_for_reflective_materials_and_up_to_the_bounce_limit() {
    // Two facing mirrors: every bounce finds the other mirror again.
    let w = world_of(
        "OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 size 1 }
         Lights { numLights 1 DirectionalLight { direction 0 0 -1 color 1 1 1 } }
         Materials { numMaterials 1 PhongMaterial { diffuseColor 0.1 0.1 0.1 reflectiveColor 0.9 0.9 0.9 } }
         Group { numObjects 2 MaterialIndex 0
           Plane { normal 0 0 1 offset 0 }
           Plane { normal 0 0 -1 offset -20 } }",
    );
    let count = |bounces| {
        let o = Options {
            bounces,
            min_weight: 0.0,
            ..opts(4, Arith::F32, TriangleTest::Barycentric)
        };
        render(&w, &o).stats.reflection_rays
    };
    assert_eq!(count(0), 0);
    assert_eq!(count(1), 16);
    assert_eq!(count(3), 48);
    // The spheres scene has no reflective material, so no reflection rays.
    assert_eq!(
        render(
            &world("spheres.txt"),
            &opts(16, Arith::F32, TriangleTest::Barycentric)
        )
        .stats
        .reflection_rays,
        0
    );
}

// ----------------------------------------------------- the exact renderer

#[test]
fn exact_barycentric_and_exact_plucker_renders_are_identical_pixel_for_pixel() {
    for (name, size) in [("edges.txt", 128), ("mesh.txt", 32)] {
        let w = world(name);
        let b = render(&w, &opts(size, Arith::Exact, TriangleTest::Barycentric));
        let p = render(&w, &opts(size, Arith::Exact, TriangleTest::Plucker));
        assert_eq!(b.hits, p.hits, "{name}");
        assert_eq!(b.color, p.color, "{name}");
    }
}

#[test]
fn in_the_edge_scene_f32_barycentric_leaves_holes_and_f32_plucker_leaves_none() {
    let w = world("edges.txt");
    let exact = render(
        &w,
        &Options {
            census: true,
            ..opts(128, Arith::Exact, TriangleTest::Barycentric)
        },
    );
    // The scene does what it claims: many camera rays run exactly through
    // shared edges, and a few through the fans' shared centre vertices.
    assert!(exact.stats.primary_edge_hits > 500, "{}", exact.stats);
    assert!(exact.stats.primary_vertex_hits >= 3, "{}", exact.stats);
    let mut found = Vec::new();
    for triangle in [TriangleTest::Barycentric, TriangleTest::Plucker] {
        let f = render(
            &w,
            &Options {
                census: true,
                ..opts(128, Arith::F32, triangle)
            },
        );
        let (_, counts) = diff(128, 128, &f.hits, &exact.hits);
        let c = rayproof::render::cli::census(
            f.hit_counts.as_ref().unwrap(),
            exact.hit_counts.as_ref().unwrap(),
        );
        assert_eq!(
            counts.holes, c.holes,
            "a diff hole is a ray that hits nothing in f32"
        );
        // Exact finds every exactly-on-edge ray on both triangles.
        assert!(c.multi >= exact.stats.primary_edge_hits, "{c:?}");
        found.push((triangle, counts.differ, c));
    }
    let [(_, bary_differ, bary), (_, pl_differ, pl)] = found[..] else {
        unreachable!()
    };
    assert!(bary_differ > 0 && pl_differ > 0, "{found:?}");
    assert!(bary.holes > 0, "{found:?}");
    // Plücker side products of a shared edge are exact negatives of each
    // other in f32, so some triangle always claims the ray: no hole, but
    // the ray may lose one of the two hits the closed triangles give it.
    assert_eq!(pl.holes, 0, "{found:?}");
    assert!(pl.lost > 0 && pl.multi_once > 0, "{found:?}");
    // Both forms hit twice on most shared-edge rays, as exact does.
    assert!(
        bary.multi_twice > bary.multi / 2 && pl.multi_twice > pl.multi / 2,
        "{found:?}"
    );
}

#[test]
fn the_padded_hierarchy_finds_every_exact_hit_that_testing_every_primitive_finds() {
    for (name, size) in [("edges.txt", 128), ("lit.txt", 24), ("mesh.txt", 8)] {
        let w = world(name);
        let mut flat = w.clone();
        flat.unbounded = (0..flat.prims.len() as u32).collect();
        flat.bvh = Bvh::default();
        flat.rest = Bvh::default();
        for arith in [Arith::Exact, Arith::F32] {
            let o = opts(size, arith, TriangleTest::Barycentric);
            assert_eq!(
                render(&w, &o).hits,
                render(&flat, &o).hits,
                "{name} {}",
                arith.name()
            );
        }
    }
}

const TIE: &str = "OrthographicCamera { center 0.25 0.25 10 direction 0 0 -1 up 0 1 0 size 0.01 }
    Materials { numMaterials 2 Material { diffuseColor 1 0 0 } Material { diffuseColor 0 0 1 } }";

#[test]
fn an_exact_tie_goes_to_the_lowest_primitive_index_in_scene_order() {
    // The same triangle twice: equal t on every ray.
    let tri = "Triangle { vertex0 0 0 0 vertex1 1 0 0 vertex2 0 1 0 }";
    for (first, second) in [(0, 1), (1, 0)] {
        let w = world_of(&format!(
            "{TIE} Group {{ numObjects 2 MaterialIndex {first} {tri} MaterialIndex {second} {tri} }}"
        ));
        for arith in [Arith::F32, Arith::Exact] {
            let r = render(&w, &opts(2, arith, TriangleTest::Barycentric));
            assert!(r.hits.iter().all(|h| *h == Some(0)), "{:?}", r.hits);
            let red_or_blue = if first == 0 {
                [1.0, 0.0, 0.0]
            } else {
                [0.0, 0.0, 1.0]
            };
            assert_eq!(r.color.unwrap().pixels[0], red_or_blue);
        }
    }
    // A plane through the triangle, listed first, wins the tie across kinds.
    let w = world_of(&format!(
        "{TIE} Group {{ numObjects 2 MaterialIndex 1 Plane {{ normal 0 0 1 offset 0 }} MaterialIndex 0 {tri} }}"
    ));
    let r = render(&w, &opts(2, Arith::Exact, TriangleTest::Plucker));
    assert!(r.hits.iter().all(|h| *h == Some(0)));
}

#[test]
fn exact_closest_hit_finds_two_spheres_meeting_the_ray_at_the_same_irrational_point_tied() {
    // From (1, 1, -5) along +z both spheres are first met at z = -sqrt(2):
    // |(1, 1, z)|² = 4 and |(1, 1, z) - (2, 0, 0)|² = 4.
    let a = "Sphere { center 0 0 0 radius 2 }";
    let b = "Sphere { center 2 0 0 radius 2 }";
    for (x, y) in [(a, b), (b, a)] {
        let w = world_of(&format!(
            "OrthographicCamera {{ center 1 1 -5 direction 0 0 1 up 0 1 0 size 0.0000001 }}
             Group {{ numObjects 2 {x} {y} }}"
        ));
        let mut tracer = rayproof::render::trace::Tracer::new(
            &w,
            rayproof::render::trace::TraceSettings {
                arith: Arith::Exact,
                triangle: TriangleTest::Barycentric,
                shadows: false,
                bounces: 0,
                min_weight: 0.0,
                filter: false,
            },
        );
        let ray = rayproof::geom::Ray::new(glam::Vec3::new(1.0, 1.0, -5.0), glam::Vec3::Z).unwrap();
        let (prim, t, _) = tracer.closest_exact(&ray, 0.0, f32::INFINITY).unwrap();
        assert_eq!(prim, 0);
        assert_eq!(t, (5.0f64 - 2f64.sqrt()) as f32);
        // The tie is at an irrational t, decided exactly.
        let exact = rayproof::query::sphere::reference(&rayproof::query::sphere::Input {
            ray,
            interval: rayproof::geom::Interval::default(),
            sphere: rayproof::geom::Sphere::new(glam::Vec3::ZERO, 2.0).unwrap(),
        })
        .unwrap();
        assert!(!exact.t.is_rational());
    }
}

// ----------------------------------------------------------------- parser

#[test]
fn the_parser_names_the_line_the_token_and_what_was_expected_for_malformed_scenes() {
    let cam = "OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 size 5 }\n";
    let cases: &[(&str, usize, &str)] = &[
        (
            "OrthographicCamera {\n center 0 0 x\n}",
            2,
            "expected a number (OrthographicCamera center), found `x`",
        ),
        (
            "OrthographicCamera center",
            1,
            "expected `{` after `OrthographicCamera`, found `center`",
        ),
        (
            "OrthographicCamera {\n center 0 0 10\n size 5\n}",
            4,
            "`OrthographicCamera` needs `direction`",
        ),
        ("Camera { }", 1, "expected one of `OrthographicCamera`"),
        (
            &format!("{cam}Group {{\n numObjects 2\n Sphere {{ center 0 0 0 radius 1 }}\n}}"),
            5,
            "object 2 of 2",
        ),
        (
            &format!("{cam}Group {{\n numObjects 1\n Sphere {{ center 0 0 0 radius 1 }}\n Sphere"),
            5,
            "after the 1 items of `Group`",
        ),
        (
            &format!("{cam}Group {{ numObjects 1\n Cube {{ }} }}"),
            3,
            "one of `Group`, `Sphere`",
        ),
        (
            &format!("{cam}Group {{ numObjects 1\n Sphere {{ center 0 0 0 radius 1 radius 2 }} }}"),
            3,
            "`radius` given twice",
        ),
        (
            &format!("{cam}Group {{ numObjects 1 Sphere {{\n center 0 0 0\n colour 1 }} }}"),
            4,
            "one of `center`, `radius` or `}` in `Sphere`",
        ),
        (
            &format!(
                "{cam}Materials {{ numMaterials 1 Material {{ diffuseColor 1 0 0 }} }}\nGroup {{ numObjects 1\n MaterialIndex 3 Sphere {{ center 0 0 0 radius 1 }} }}"
            ),
            4,
            "MaterialIndex 3 is out of range",
        ),
        (
            &format!("{cam}Materials {{\n numMaterials two }}"),
            3,
            "a whole number (numMaterials)",
        ),
        (
            &format!("{cam}Lights {{ numLights 1\n SpotLight {{ }} }}"),
            3,
            "`DirectionalLight` or `PointLight` (light 1 of 1)",
        ),
        (
            &format!("{cam}Group {{ numObjects 1 Transform {{\n Shear 1 }} }}"),
            3,
            "a transform (`Translate`",
        ),
        (
            &format!(
                "{cam}Group {{ numObjects 1 Transform {{ Matrix {{ 1 0 0 0\n 0 1 0 }} Sphere {{ }} }} }}"
            ),
            3,
            "Matrix entry 8 of 16",
        ),
        (
            &format!(
                "{cam}Group {{ numObjects 1 Polygon {{ numVertices 3\n vertex 0 0 0 vertex 1 0 0\n }} }}"
            ),
            4,
            "`vertex` (vertex 3 of 3 of `Polygon`)",
        ),
        (
            &format!("{cam}{cam}"),
            2,
            "`OrthographicCamera` given twice",
        ),
        (
            &format!("{cam}\n\n"),
            3,
            "expected a `Group`, found the end of the file",
        ),
        ("Group { numObjects 0 }", 1, "expected a camera"),
        (
            &format!("{cam}Background {{ color 0 0 1e99 }}"),
            2,
            "found `1e99`",
        ),
    ];
    for (text, line, message) in cases {
        let err: ParseError = parse_scene(text).expect_err(text);
        assert_eq!(err.line(), *line, "{text}\n=> {err}");
        let shown = err.to_string();
        assert!(shown.starts_with(&format!("line {line}: ")), "{shown}");
        assert!(
            shown.contains(message),
            "{text}\n=> {shown}\nwanted: {message}"
        );
    }
}

#[test]
fn the_json_form_of_a_scene_is_the_same_scene_as_its_text_form() {
    let text = parse_scene(&std::fs::read_to_string(scene_path("spheres.txt")).unwrap()).unwrap();
    let json =
        Scene::from_json(&std::fs::read_to_string(scene_path("spheres.json")).unwrap()).unwrap();
    assert_eq!(text, json);
    // And every shipped text scene survives a round trip through JSON.
    for name in ["lit.txt", "edges.txt", "mesh.txt"] {
        let s = parse_scene(&std::fs::read_to_string(scene_path(name)).unwrap()).unwrap();
        assert_eq!(Scene::from_json(&s.to_json()).unwrap(), s, "{name}");
    }
}

#[test]
fn obj_and_scene_errors_found_while_building_name_the_file_and_line() {
    let dir = std::env::temp_dir().join(format!("rayproof-render-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("bad.obj"), "v 0 0 0\nv 1 0 0\nf 1 2 7\n").unwrap();
    std::fs::write(
        dir.join("scene.txt"),
        "OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 size 5 }\nGroup { numObjects 1 TriangleMesh { obj_file bad.obj } }",
    )
    .unwrap();
    let err = load(&dir.join("scene.txt")).unwrap_err().to_string();
    assert!(
        err.contains("bad.obj: line 3: vertex index 7 is out of range"),
        "{err}"
    );
    std::fs::write(
        dir.join("neg.txt"),
        "OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 size 5 }\nGroup { numObjects 1 Sphere { center 0 0 0 radius -1 } }",
    )
    .unwrap();
    let err = load(&dir.join("neg.txt")).unwrap_err().to_string();
    assert!(
        err.contains("group[0].sphere: sphere.radius is -1"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

// ----------------------------------------------------------- command line

#[test]
fn the_course_command_line_writes_png_and_tga_images_and_reports_the_diff() {
    let dir = std::env::temp_dir().join(format!("rayproof-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_rayproof"))
        .arg("render")
        .arg("-input")
        .arg(scene_path("spheres.txt"))
        .args(["-size", "20", "16", "-output"])
        .arg(dir.join("out.png"))
        .args(["-depth", "8", "11"])
        .arg(dir.join("depth.tga"))
        .arg("-normals")
        .arg(dir.join("normals.png"))
        .args(["--arith", "both", "--stats", "--diff"])
        .arg(dir.join("diff.png"))
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("diff (barycentric f32 vs exact): 0 pixels differ"),
        "{stdout}"
    );
    assert!(
        stdout.contains("rays: primary 320, shadow 0, reflection 0"),
        "{stdout}"
    );
    for png in ["out.png", "out-f32.png", "normals.png", "diff.png"] {
        let bytes = std::fs::read(dir.join(png)).unwrap();
        assert_eq!(&bytes[1..4], b"PNG", "{png}");
    }
    let tga = std::fs::read(dir.join("depth.tga")).unwrap();
    assert_eq!(tga.len(), 18 + 20 * 16 * 3);
    assert_eq!(&tga[12..16], &[20, 0, 16, 0]);

    let bad = std::process::Command::new(env!("CARGO_BIN_EXE_rayproof"))
        .args([
            "render",
            "-input",
            "/nonexistent/scene.txt",
            "-size",
            "4",
            "4",
        ])
        .output()
        .unwrap();
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("/nonexistent/scene.txt"));
    std::fs::remove_dir_all(&dir).ok();
}

// ------------------------------------------------- the committed images

fn decode_png(path: &Path) -> (u32, u32, Vec<u8>) {
    let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    let mut reader = png::Decoder::new(file).read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

fn assert_image(name: &str, image: &rayproof::render::image::Image) {
    let (w, h, bytes) = decode_png(&scene_path("images").join(name));
    assert_eq!((w, h), (image.width, image.height), "{name}");
    assert!(
        bytes == image.to_rgb8(),
        "scenes/images/{name} is not what the renderer makes now: rerun scripts/render-images.sh"
    );
}

#[test]
fn the_committed_images_are_what_the_commands_of_scripts_render_images_make() {
    let base = Options::new(200, 200);
    let spheres = render(
        &world("spheres.txt"),
        &Options {
            depth: Some((8.0, 11.0)),
            ..base
        },
    );
    assert_image("spheres.png", spheres.color.as_ref().unwrap());
    assert_image("spheres-depth.png", spheres.depth.as_ref().unwrap());
    let lit = render(
        &world("lit.txt"),
        &Options {
            normals: true,
            shadows: true,
            ..Options::new(256, 256)
        },
    );
    assert_image("lit.png", lit.color.as_ref().unwrap());
    assert_image("lit-normals.png", lit.normals.as_ref().unwrap());
    assert_image(
        "mesh.png",
        render(&world("mesh.txt"), &Options::new(256, 256))
            .color
            .as_ref()
            .unwrap(),
    );
    let edges = world("edges.txt");
    let exact = render(&edges, &opts(128, Arith::Exact, TriangleTest::Barycentric));
    assert_image("edges.png", exact.color.as_ref().unwrap());
    for (triangle, f32_image, diff_image) in [
        (
            TriangleTest::Barycentric,
            "edges-f32.png",
            "edges-diff-barycentric.png",
        ),
        (
            TriangleTest::Plucker,
            "edges-plucker-f32.png",
            "edges-diff-plucker.png",
        ),
    ] {
        let f = render(&edges, &opts(128, Arith::F32, triangle));
        assert_image(f32_image, f.color.as_ref().unwrap());
        assert_image(diff_image, &diff(128, 128, &f.hits, &exact.hits).0);
    }
}

#[test]
fn the_certified_filter_changes_no_exact_decision_only_the_work() {
    for (name, size) in [("edges.txt", 128), ("mesh.txt", 32), ("lit.txt", 24)] {
        let w = world(name);
        for triangle in TriangleTest::ALL {
            let plain = render(
                &w,
                &Options {
                    shadows: true,
                    ..opts(size, Arith::Exact, triangle)
                },
            );
            let filtered = render(
                &w,
                &Options {
                    shadows: true,
                    filter: true,
                    ..opts(size, Arith::Exact, triangle)
                },
            );
            assert_eq!(plain.hits, filtered.hits, "{name} {}", triangle.name());
            assert_eq!(plain.color, filtered.color, "{name} {}", triangle.name());
            assert_eq!(plain.stats.certified_misses, 0);
            assert!(filtered.stats.certified_misses > 0, "{name}");
        }
    }
}
