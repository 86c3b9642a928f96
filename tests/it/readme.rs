//! The documentation's commands are tests: every ```console block of
//! README.md and docs/format.md is run (`$ rayproof …` against the built
//! binary, from the repository root) and its printed output and exit code
//! compared with the block's (trycmd; `[..]` and `...` elide what depends
//! on the machine). A changed flag, row or figure fails here.
//! Blocks fenced as ```sh (installs, the full campaign) are not run.
//!
//! To see what a block prints now: `TRYCMD=dump cargo test --test it readme`.

#[test]
fn the_readme_and_format_commands_print_what_they_document() {
    trycmd::TestCases::new()
        .register_bin("rayproof", trycmd::cargo::cargo_bin!("rayproof"))
        .case("README.md")
        .case("docs/format.md");
}

/// Every `wrong` figure of docs/maps.md's tables is the count the gallery
/// script wrote for that image (docs/gallery/counts.jsonl): a map redrawn
/// with other counts, or a figure typed by hand, fails here.
#[test]
fn the_maps_page_figures_are_the_gallery_counts() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let counts = std::fs::read_to_string(root.join("docs/gallery/counts.jsonl")).unwrap();
    let wrong: std::collections::HashMap<String, u64> = counts
        .lines()
        .map(|l| {
            let v: serde_json::Value = serde_json::from_str(l).unwrap();
            let out = v["out"].as_str().unwrap().trim_start_matches("docs/");
            (out.to_string(), v["counts"]["wrong"].as_u64().unwrap())
        })
        .collect();
    let page = std::fs::read_to_string(root.join("docs/maps.md")).unwrap();
    let mut checked = 0;
    let mut stale = Vec::new();
    for line in page.lines().filter(|l| l.starts_with('|')) {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        // A map cell `![…](gallery/X.png)` is followed by its `wrong` cell.
        for (k, cell) in cells.iter().enumerate() {
            let Some(start) = cell.find("](") else {
                continue;
            };
            let image = cell[start + 2..].trim_end_matches(')');
            let figure = cells.get(k + 1).and_then(|c| c.parse::<u64>().ok());
            match (wrong.get(image), figure) {
                (Some(&n), Some(f)) if n == f => checked += 1,
                (n, f) => stale.push(format!("{image}: page says {f:?}, counts say {n:?}")),
            }
        }
    }
    assert!(
        stale.is_empty(),
        "docs/maps.md is stale:\n{}",
        stale.join("\n")
    );
    assert!(
        checked >= 20,
        "only {checked} figures found: the table's layout changed"
    );
}
