//! Holes through `rayproof judge`: a missed exact hit is a `crack` iff the
//! triangles the exact rule hits at the closest point cover a
//! neighbourhood of it seen along the ray (issue 32), for `closest_hit`
//! rows and for groups alike.

use std::process::{Command, Stdio};

/// `rayproof judge -` on `input`: its rows and its standard error.
fn judge(input: &str) -> (Vec<serde_json::Value>, String) {
    use std::io::Write;
    let mut child = Command::new(env!("CARGO_BIN_EXE_rayproof"))
        .args(["judge", "-"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    // Every claim here is a miss of an exact hit: exit code 1.
    assert_eq!(out.status.code(), Some(1), "{out:?}");
    let rows = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    (rows, String::from_utf8(out.stderr).unwrap())
}

/// Issue 32's closed L-shaped prism, `[0, 2] × [0, 1] ∪ [0, 1] × [0, 2]`
/// by `z` in `[0, 1]`, its reflex edge at `x = y = 1`.
const L_PRISM: &str = r#"{"vertices":[[0,0,0],[2,0,0],[2,1,0],[1,1,0],[1,2,0],[0,2,0],[0,0,1],[2,0,1],[2,1,1],[1,1,1],[1,2,1],[0,2,1]],"triangles":[[6,7,8],[0,2,1],[6,8,9],[0,3,2],[6,9,10],[0,4,3],[6,10,11],[0,5,4],[0,1,7],[0,7,6],[1,2,8],[1,8,7],[2,3,9],[2,9,8],[3,4,10],[3,10,9],[4,5,11],[4,11,10],[5,0,6],[5,6,11]]}"#;

#[test]
fn judge_calls_the_l_prisms_reflex_vertex_touched_a_graze_and_entered_a_crack() {
    let line = |origin: &str, dir: &str| {
        format!(
            r#"{{"query":"closest_hit","mesh":{L_PRISM},"ray":{{"origin":{origin},"dir":{dir}}},"claim":{{"hit":false}}}}"#
        )
    };
    let input = [
        // Issue 32's ray: it touches (1, 1, 1) on its way into the notch.
        line("[0.5,0.5,2]", "[0.5,0.5,-1]"),
        // Through the same vertex into the solid.
        line("[1.5,1.5,2]", "[-0.5,-0.5,-1]"),
        // Straight down onto it: the concave corner of the silhouette.
        line("[1,1,2]", "[0,0,-1]"),
    ]
    .join("\n");
    let (rows, stderr) = judge(&input);
    let got: Vec<(&str, &str, &str)> = rows
        .iter()
        .map(|r| {
            (
                r["verdict"].as_str().unwrap(),
                r["hole"].as_str().unwrap(),
                r["exact"]["location"].as_str().unwrap(),
            )
        })
        .collect();
    assert_eq!(
        got,
        [
            ("false_miss", "graze", "vertex"),
            ("false_miss", "crack", "vertex"),
            ("false_miss", "graze", "vertex"),
        ],
        "{stderr}"
    );
}

#[test]
fn judge_calls_a_group_pinched_at_a_vertex_a_graze_and_its_closed_fan_a_crack() {
    // Four quarter triangles round the origin; the pinch is two opposite
    // ones (a bow tie), the fan all four.
    let quarters = [
        "[[0,0,0],[1,-1,0],[1,1,0]]",
        "[[0,0,0],[1,1,0],[-1,1,0]]",
        "[[0,0,0],[-1,1,0],[-1,-1,0]]",
        "[[0,0,0],[-1,-1,0],[1,-1,0]]",
    ];
    let member = |group: &str, tri: &str| {
        format!(
            r#"{{"query":"barycentric","group":"{group}","ray":{{"origin":[0,0,1],"dir":[0,0,-1]}},"triangle":{tri},"claim":{{"hit":false}}}}"#
        )
    };
    let mut lines: Vec<String> = [quarters[0], quarters[2]]
        .iter()
        .map(|t| member("pinch", t))
        .collect();
    lines.extend(quarters.iter().map(|t| member("fan", t)));
    // Three of them: an open fan, three quarters of the turn.
    lines.extend(quarters[..3].iter().map(|t| member("open", t)));
    let (rows, stderr) = judge(&lines.join("\n"));
    assert!(
        rows.iter().all(|r| r["verdict"] == "false_miss"),
        "{rows:?}"
    );
    assert!(
        stderr.contains("groups 3: holes 3 (1 cracks, 2 grazes, 0 other)"),
        "{stderr}"
    );
}
