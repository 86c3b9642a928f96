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
