//! `include/rayproof.h` is what cbindgen makes of `src/lib.rs` today: the
//! committed header is regenerated and compared, so a change to the ABI
//! that forgets the header fails here. `RAYPROOF_UPDATE_HEADER=1` rewrites
//! it instead (see the crate doc for why the header is committed).

use std::path::Path;

#[test]
fn the_committed_header_is_what_cbindgen_generates() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml")).expect("cbindgen.toml");
    let mut fresh = Vec::new();
    cbindgen::Builder::new()
        .with_config(config)
        .with_src(dir.join("src/lib.rs"))
        .generate()
        .expect("cbindgen reads src/lib.rs")
        .write(&mut fresh);
    let fresh = String::from_utf8(fresh).expect("the header is UTF-8");
    let path = dir.join("include/rayproof.h");
    if std::env::var_os("RAYPROOF_UPDATE_HEADER").is_some() {
        std::fs::write(&path, &fresh).expect("writing include/rayproof.h");
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    if committed != fresh {
        let first = committed
            .lines()
            .zip(fresh.lines())
            .position(|(a, b)| a != b)
            .unwrap_or(committed.lines().count().min(fresh.lines().count()));
        panic!(
            "include/rayproof.h is stale (first difference at line {}):\n  committed: {:?}\n  generated: {:?}\n\
             run `RAYPROOF_UPDATE_HEADER=1 cargo test -p rayproof-c --test header` and commit the header",
            first + 1,
            committed.lines().nth(first).unwrap_or("<end>"),
            fresh.lines().nth(first).unwrap_or("<end>"),
        );
    }
}
