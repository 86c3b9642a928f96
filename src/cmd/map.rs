//! `rayproof map`: a robustness map of one form around one hard case.

use anyhow::{Result, bail};
use rayproof::map::{self, Cell, Spec};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// The arguments of `rayproof map`.
#[derive(clap::Args)]
pub struct Args {
    #[arg(long, help = format!(
        "The test: {} (the tests with map presets).",
        rayproof::TEST_NAMES
            .iter()
            .filter(|t| !rayproof::map::arounds(t).is_empty())
            .copied()
            .collect::<Vec<_>>()
            .join(", ")
    ))]
    pub test: String,
    /// The form to map (`robust` for the exact decision); an unknown name
    /// lists the test's forms.
    #[arg(long, default_value = "textbook")]
    pub form: String,
    /// The hard case: `edge` or `vertex` (a ray through a mesh's shared edge
    /// or vertex, a point on a polygon's edge or vertex, a ray through a
    /// polygon's edge or vertex); for slab `edge`: a ray grazing a box's
    /// silhouette edge.
    #[arg(long, default_value = "edge", conflicts_with = "class")]
    pub around: String,
    /// Any generator class instead of --around (`campaign --list-classes`).
    #[arg(long)]
    pub class: Option<String>,
    /// The map covers ULPS × ULPS consecutive f32 values of the two inputs
    /// varied: even, 2 to 4096, and ULPS × ULPS × the case's primitives (a
    /// mesh group has several) at most 16777216 decisions.
    #[arg(long, default_value_t = 256)]
    pub ulps: u32,
    /// Pixels per cell: 1 to 16, and ULPS × SCALE at most 4096 pixels a
    /// side.
    #[arg(long, default_value_t = 2)]
    pub scale: u32,
    /// The generators' seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The case index within its class (default: the first whose exact
    /// boundary crosses the map).
    #[arg(long)]
    pub index: Option<u64>,
    /// The picture (.png or .tga), checked before any work.
    #[arg(long)]
    pub out: PathBuf,
}

fn check_out(out: &Path) -> Result<()> {
    if rayproof::render::image::Format::of(out).is_none() {
        bail!("{}: the picture is .png or .tga", out.display());
    }
    if let Some(parent) = out.parent().filter(|d| !d.as_os_str().is_empty())
        && !parent.is_dir()
    {
        bail!(
            "cannot write {}: {} is not a directory",
            out.display(),
            parent.display()
        );
    }
    if out.is_dir() {
        bail!("{} is a directory", out.display());
    }
    Ok(())
}

/// Runs `rayproof map`: writes the picture, prints the counts as one JSON
/// line.
pub(crate) fn run(args: &Args) -> Result<ExitCode> {
    let class = match &args.class {
        Some(c) => c.clone(),
        None => match map::class_around(&args.test, &args.around) {
            Some(c) => c.to_string(),
            // No presets: an unknown test, or one map does not draw, which
            // `map::compute` refuses with its reason before any work.
            None if map::arounds(&args.test).is_empty() => args.around.clone(),
            None => bail!(
                "--around {:?} is not a case of {:?}; it has {}",
                args.around,
                args.test,
                map::arounds(&args.test).join(", ")
            ),
        },
    };
    // Every size is checked before any work (the work itself, which needs
    // the case's primitives, in `map::compute` before its grid).
    map::check_size(args.ulps, args.scale)?;
    check_out(&args.out)?;
    let spec = Spec {
        test: args.test.clone(),
        form: args.form.clone(),
        class,
        ulps: args.ulps,
        seed: args.seed,
        index: args.index,
    };
    let m = map::compute(&spec).map_err(|e| anyhow::anyhow!(e))?;
    m.try_image(args.scale)?
        .write(&args.out)
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    let counts = m.counts();
    let row = serde_json::json!({
        "test": spec.test, "form": spec.form, "class": spec.class, "ulps": spec.ulps,
        "seed": spec.seed, "index": m.index, "axes": m.axes,
        "out": args.out.display().to_string(), "counts": counts,
    });
    note!(
        "wrote {}: {} of {} cells wrong ({}); legend: {}",
        args.out.display(),
        counts.wrong,
        counts.cells,
        counts
            .by_kind
            .iter()
            .map(|(k, n)| format!("{k} {n}"))
            .collect::<Vec<_>>()
            .join(", "),
        Cell::ALL
            .iter()
            .map(|c| {
                let [r, g, b] = c.rgb();
                format!("{} #{r:02x}{g:02x}{b:02x}", c.name())
            })
            .collect::<Vec<_>>()
            .join(", ")
    );
    let mut o = super::stdout();
    match writeln!(o, "{row}").and_then(|()| o.flush()) {
        Err(e) if super::is_broken_pipe(&e) => {}
        Err(e) => return super::output_failure(e, "standard output"),
        Ok(()) => {}
    }
    Ok(ExitCode::SUCCESS)
}
