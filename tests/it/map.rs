//! Robustness maps: the counts of each preset map are snapshotted (a
//! change in any form's answers near its boundary shows here), and the
//! robust form's map has no wrong cell anywhere.

use rayproof::TEST_NAMES;
use rayproof::map::{self, Spec, arounds, class_around, form_names};

fn spec(test: &str, around: &str, form: &str, ulps: u32) -> Spec {
    Spec {
        test: test.into(),
        form: form.into(),
        class: class_around(test, around).unwrap().into(),
        ulps,
        seed: 1,
        index: None,
    }
}

#[test]
fn the_robust_form_has_no_wrong_cell_in_any_preset_map() {
    for test in TEST_NAMES {
        for around in arounds(test) {
            let m = map::compute(&spec(test, around, "robust", 64)).unwrap();
            let c = m.counts();
            assert_eq!(c.wrong, 0, "{test} around {around}: {c:?}");
            assert_eq!(c.cells, 64 * 64);
        }
    }
}

#[test]
fn preset_map_counts_of_every_form() {
    let mut lines = Vec::new();
    for test in TEST_NAMES {
        for around in arounds(test) {
            for form in form_names(test) {
                let m = map::compute(&spec(test, around, form, 64)).unwrap();
                let c = m.counts();
                let kinds: Vec<String> =
                    c.by_kind.iter().map(|(k, n)| format!("{k} {n}")).collect();
                lines.push(format!(
                    "{test} {around} (index {}) {form}: {} wrong; {}",
                    m.index,
                    c.wrong,
                    kinds.join(", ")
                ));
            }
        }
    }
    insta::assert_snapshot!(lines.join("\n"));
}

#[test]
fn the_f32_textbook_forms_fail_somewhere_on_the_triangle_and_slab_maps() {
    // The maps are of hard cases: a form that is never wrong on them would
    // make the pictures (and this tool) pointless.
    for (test, around) in [
        ("barycentric", "edge"),
        ("plucker", "edge"),
        ("slab", "edge"),
    ] {
        let c = map::compute(&spec(test, around, "textbook", 64))
            .unwrap()
            .counts();
        assert!(c.wrong > 0, "{test} {around}: {c:?}");
    }
}

#[test]
fn bad_specs_are_refused_with_the_reason() {
    let mut s = spec("barycentric", "edge", "textbook", 64);
    s.form = "nope".into();
    let e = map::compute(&s).unwrap_err().to_string();
    assert!(e.contains("textbook"), "lists the forms: {e}");
    let mut s = spec("barycentric", "edge", "textbook", 63);
    s.ulps = 63;
    assert!(map::compute(&s).unwrap_err().to_string().contains("even"));
    let mut s = spec("barycentric", "edge", "textbook", 64);
    s.class = "nope".into();
    assert!(
        map::compute(&s)
            .unwrap_err()
            .to_string()
            .contains("no class")
    );
}

#[test]
fn the_picture_has_the_cells_at_the_scale_with_the_boundary_drawn() {
    let m = map::compute(&spec("slab", "edge", "robust", 16)).unwrap();
    let img = m.image(4);
    assert_eq!((img.width, img.height), (64, 64));
    let black = img.pixels.iter().filter(|p| **p == [0.0; 3]).count();
    assert!(black > 0, "the exact boundary is drawn");
}
