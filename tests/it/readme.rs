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

/// The help texts and docs/format.md name every field and verdict the code
/// knows: a verdict or claim field added to the code and not to both
/// fails here, as does an `expect` field missing from the format page.
#[test]
fn the_help_texts_and_the_format_page_list_what_the_code_knows() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let format = std::fs::read_to_string(root.join("docs/format.md")).unwrap();
    let help = |command: &str| {
        let out = std::process::Command::new(trycmd::cargo::cargo_bin!("rayproof"))
            .args([command, "--help"])
            .output()
            .unwrap();
        assert!(out.status.success(), "{command} --help");
        String::from_utf8(out.stdout).unwrap()
    };
    let section = |heading: &str| {
        let start = format.find(heading).unwrap_or_else(|| panic!("{heading}"));
        let rest = &format[start + heading.len()..];
        rest[..rest.find("\n## ").unwrap_or(rest.len())].to_string()
    };
    let judge = help("judge");
    let claims = section("## Claims and judge rows");
    let expect = section("## `expect`");
    let mut missing = Vec::new();
    for test in rayproof::TEST_NAMES {
        let row = format!("| `{test}` |");
        match format.lines().find(|l| l.starts_with(&row)) {
            None => missing.push(format!("format.md's query table has no row for {test}")),
            Some(line) => {
                // The fields column: the cell after the query's name.
                let line = line.split('|').nth(2).unwrap_or("");
                let fields: &[&str] = rayproof::with_test_named!(test, |T| T::FIELDS, &[]);
                for field in fields {
                    if !line.contains(&format!("`{field}")) {
                        missing.push(format!("format.md's row of {test} does not name `{field}`"));
                    }
                }
            }
        }
    }
    let (campaign, map) = (help("campaign"), help("map"));
    for test in rayproof::TEST_NAMES {
        if !campaign.contains(test) {
            missing.push(format!("campaign --help does not name the test {test}"));
        }
        let has_presets = !rayproof::map::arounds(test).is_empty();
        if map.contains(test) != has_presets {
            missing.push(format!("map --help and the map presets differ on {test}"));
        }
    }
    for v in rayproof::judge::Verdict::ALL {
        let name = format!("`{}`", v.name());
        for (what, text) in [("judge --help", &judge), ("format.md's claims", &claims)] {
            if !text.contains(&name) {
                missing.push(format!("{what} does not name the verdict {name}"));
            }
        }
    }
    for field in rayproof::judge::CLAIM_FIELDS {
        let name = format!("`{field}`");
        for (what, text) in [("judge --help", &judge), ("format.md's claims", &claims)] {
            if !text.contains(&name) {
                missing.push(format!("{what} does not name the claim field {name}"));
            }
        }
    }
    for field in rayproof::check::EXPECT_FIELDS {
        if !expect.contains(&format!("`{field}`")) {
            missing.push(format!("format.md's expect does not name `{field}`"));
        }
    }
    assert!(missing.is_empty(), "{}", missing.join("\n"));
}
