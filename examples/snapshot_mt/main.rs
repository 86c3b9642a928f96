//! A renderer's own regression test, as a renderer author writes it in
//! their repository: their Möller–Trumbore, tried by `rayproof::trial` on
//! the hard ray–triangle classes and judged exactly, the scorecard kept as
//! an insta snapshot (`examples/snapshot_mt/snapshots/`). A change to the function
//! that changes any verdict changes the snapshot, and the snapshot's diff
//! names the class that moved.
//!
//! `cargo test --example snapshot_mt` runs the tests (CI does, in `cargo
//! test`); `cargo run --example snapshot_mt` prints the scorecard, and
//! `cargo run --example snapshot_mt -- --regressed` that of the function
//! with its one-character regression (`<` for `<=` in the edge test).

mod user_mt;

use glam::Vec3;
use rayproof::trial::{self, Ray, Scorecard, Trial};
use user_mt::{moller_trumbore, moller_trumbore_regressed};

/// The trial the snapshot keeps, 200 cases a class: rays through a
/// triangle's vertices and edges (where this Möller–Trumbore is exact),
/// through the shared edge of two triangles and just inside or outside an
/// edge (where f32 is not, so the snapshot keeps its failures too), and
/// random rays.
pub fn the_trial() -> Trial {
    Trial::default()
        .classes(&["vertex", "edge", "mesh_edge", "near_boundary", "random"])
        .count(200)
        .max_failures(3)
}

/// The scorecard of `f` on [`the_trial`].
pub fn scorecard(f: fn(&Ray, &[Vec3; 3]) -> Option<f32>) -> Scorecard {
    trial::triangle(&the_trial(), f).expect("the trial's plan is valid")
}

fn main() {
    let regressed = std::env::args().any(|a| a == "--regressed");
    let f = if regressed {
        moller_trumbore_regressed
    } else {
        moller_trumbore
    };
    let card = scorecard(f);
    println!(
        "{}",
        serde_json::to_string_pretty(&card).expect("a scorecard serializes")
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_scorecard_of_moller_trumbore_is_its_snapshot() {
        insta::assert_json_snapshot!(scorecard(moller_trumbore));
    }

    /// What the snapshot test above does on the regressed function: its
    /// scorecard is not the snapshot, and the classes whose counts moved
    /// are those of rays through or just by edges and vertices, and never
    /// the random rays'.
    #[test]
    fn a_one_character_regression_changes_the_snapshot_in_the_edge_classes() {
        let (good, bad) = (
            scorecard(moller_trumbore),
            scorecard(moller_trumbore_regressed),
        );
        assert_ne!(
            serde_json::to_value(&good).unwrap(),
            serde_json::to_value(&bad).unwrap()
        );
        let moved: Vec<&str> = good
            .classes
            .iter()
            .filter(|(class, counts)| bad.classes.get(*class) != Some(counts))
            .map(|(class, _)| class.as_str())
            .collect();
        assert!(!moved.is_empty());
        assert!(
            moved
                .iter()
                .all(|c| ["vertex", "edge", "mesh_edge", "near_boundary"].contains(c)),
            "{moved:?}"
        );
        assert!(
            moved.contains(&"vertex") && moved.contains(&"edge"),
            "{moved:?}"
        );
        // It only drops hits: more false misses, no more false hits.
        assert!(bad.count("false_miss") > good.count("false_miss"));
        assert!(bad.count("false_hit") <= good.count("false_hit"));
    }
}
