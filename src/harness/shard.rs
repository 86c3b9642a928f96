//! `--shard auto`: which shard this process is, read from the variables
//! a batch engine gives each task of an array of jobs.
//!
//! * A **Slurm array job** (`sbatch --array=0-3`): shard
//!   `(SLURM_ARRAY_TASK_ID − SLURM_ARRAY_TASK_MIN) / SLURM_ARRAY_TASK_STEP`
//!   of `SLURM_ARRAY_TASK_COUNT`. Task IDs need not start at 0
//!   (`--array=1-8` gives shards 0/8 … 7/8) and may step
//!   (`--array=0-15:2`, IDs 0, 2, … 14, gives 0/8 … 7/8), but they must be evenly spaced
//!   from MIN to MAX: an array such as `--array=1,2,5` is refused, since no
//!   shard count makes its IDs a whole campaign.
//! * A **Kubernetes Indexed Job** (`completionMode: Indexed`): shard
//!   `JOB_COMPLETION_INDEX` of [`COUNT_VAR`] (`RAYPROOF_SHARD_COUNT`),
//!   which the manifest sets to the Job's `completions`: Kubernetes gives a
//!   pod its index but not the count.
//!
//! When [`COUNT_VAR`] is set in a Slurm array job it must equal
//! `SLURM_ARRAY_TASK_COUNT`; when both engines' variables are set they
//! must name the same shard. Anything else (no engine's variables, a
//! value that is not a plain decimal number, an index not below the
//! count, a variable missing from a set) is an error naming the variable.
//!
//! `from_env` takes the variables as a function, so it is tested without
//! touching the process environment.
//!
//! ```
//! use rayproof::harness::shard::from_env;
//! let vars = [
//!     ("SLURM_ARRAY_TASK_ID", "3"),
//!     ("SLURM_ARRAY_TASK_MIN", "1"),
//!     ("SLURM_ARRAY_TASK_MAX", "4"),
//!     ("SLURM_ARRAY_TASK_STEP", "1"),
//!     ("SLURM_ARRAY_TASK_COUNT", "4"),
//! ];
//! let get = |v: &str| vars.iter().find(|(k, _)| *k == v).map(|(_, x)| x.to_string());
//! assert_eq!(from_env(get).unwrap().shard, (2, 4));
//! ```

/// The variable that gives a Kubernetes Indexed Job's shard count (the
/// Job's `completions`); in a Slurm array job, a check of
/// `SLURM_ARRAY_TASK_COUNT`.
pub const COUNT_VAR: &str = "RAYPROOF_SHARD_COUNT";

/// Slurm's variables of an array task, as `sbatch` sets them.
const SLURM_ID: &str = "SLURM_ARRAY_TASK_ID";
const SLURM_COUNT: &str = "SLURM_ARRAY_TASK_COUNT";
const SLURM_MIN: &str = "SLURM_ARRAY_TASK_MIN";
const SLURM_MAX: &str = "SLURM_ARRAY_TASK_MAX";
const SLURM_STEP: &str = "SLURM_ARRAY_TASK_STEP";
/// The index Kubernetes gives each pod of an Indexed Job.
const K8S_INDEX: &str = "JOB_COMPLETION_INDEX";

/// The shard `--shard auto` found, and where it found it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Auto {
    /// `(k, n)`: shard `k` of `n`, `k < n`.
    pub shard: (u64, u64),
    /// Which engine's variables gave it, for a note on standard error.
    pub source: String,
}

/// Why `--shard` names no shard: each variant says which variable, or
/// the label, is wrong and how to mend it.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ShardError {
    /// A `K/N` label that is not one.
    #[error("shard {0:?} is not K/N with 0 <= K < N")]
    Label(String),
    /// A variable that is not a plain decimal number.
    #[error("--shard auto: {name}={value:?} is not a non-negative decimal integer")]
    NotANumber {
        /// The variable.
        name: String,
        /// Its value.
        value: String,
    },
    /// A variable too large for a shard number.
    #[error("--shard auto: {name}={value} is too large")]
    TooLarge {
        /// The variable.
        name: String,
        /// Its value.
        value: String,
    },
    /// A Slurm array variable set without the task ID.
    #[error("--shard auto: {0} is set but not {SLURM_ID}: not a whole Slurm array task")]
    SlurmPartial(String),
    /// The task ID set without a variable Slurm sets with it.
    #[error("--shard auto: {SLURM_ID} is set but not {0}, which Slurm sets for every array task")]
    SlurmMissing(String),
    /// A zero task count or step.
    #[error("--shard auto: {SLURM_COUNT}={count} and {SLURM_STEP}={step}: both must be at least 1")]
    SlurmZero {
        /// The task count.
        count: u64,
        /// The step.
        step: u64,
    },
    /// Task IDs that are not `MIN, MIN + STEP, …`.
    #[error(
        "--shard auto: the array's task IDs are not evenly spaced ({count} tasks from {min} to {} \
         in steps of {step}): the shard is (ID - MIN) / STEP of COUNT, which needs \
         sbatch --array=MIN-MAX[:STEP], e.g. --array=0-{}",
        max.map_or("?".to_string(), |m| m.to_string()),
        count - 1
    )]
    Uneven {
        /// The task count.
        count: u64,
        /// The first ID.
        min: u64,
        /// The last ID, if stated.
        max: Option<u64>,
        /// The step.
        step: u64,
    },
    /// A task ID outside the array.
    #[error(
        "--shard auto: {SLURM_ID}={id} is not one of the array's IDs ({min} to {last} in steps of \
         {step})"
    )]
    NotAnId {
        /// The task ID.
        id: u64,
        /// The first ID.
        min: u64,
        /// The last ID.
        last: u64,
        /// The step.
        step: u64,
    },
    /// `RAYPROOF_SHARD_COUNT=0`.
    #[error("--shard auto: {COUNT_VAR}=0: the count must be at least 1")]
    ZeroCount,
    /// The stated count and Slurm's differ.
    #[error("--shard auto: {COUNT_VAR}={given} but {SLURM_COUNT}={slurm}: they must agree")]
    CountsDisagree {
        /// `RAYPROOF_SHARD_COUNT`.
        given: u64,
        /// `SLURM_ARRAY_TASK_COUNT`.
        slurm: u64,
    },
    /// A Kubernetes index without the count.
    #[error(
        "--shard auto: {K8S_INDEX}={0} is set (a Kubernetes Indexed Job) but not {COUNT_VAR}: set \
         it to the Job's spec.completions"
    )]
    K8sNoCount(u64),
    /// A Kubernetes index not below the count.
    #[error(
        "--shard auto: {K8S_INDEX}={index} is not below {COUNT_VAR}={count}: the count must be the \
         Job's spec.completions"
    )]
    K8sIndex {
        /// The index.
        index: u64,
        /// The count.
        count: u64,
    },
    /// Both engines' variables set, naming different shards.
    #[error(
        "--shard auto: the Slurm array task is shard {}/{} but the Kubernetes index is shard {}/{}: \
         both engines' variables are set and disagree",
        slurm.0, slurm.1, k8s.0, k8s.1
    )]
    EnginesDisagree {
        /// Slurm's shard.
        slurm: (u64, u64),
        /// Kubernetes' shard.
        k8s: (u64, u64),
    },
    /// No engine's variables (`count_set`: the count was given without an
    /// index; `slurm_job`: a Slurm job that is not an array job).
    #[error(
        "--shard auto found no batch engine's shard{}: it reads a Slurm array job's {SLURM_ID} \
         (sbatch --array) or a Kubernetes Indexed Job's {K8S_INDEX} with {COUNT_VAR}; elsewhere \
         give --shard K/N",
        no_engine_hint(*count_set, *slurm_job)
    )]
    NoEngine {
        /// [`COUNT_VAR`] is set.
        count_set: bool,
        /// `SLURM_JOB_ID` is set.
        slurm_job: bool,
    },
}

/// What `--shard auto` found instead of a shard, for its error.
fn no_engine_hint(count_set: bool, slurm_job: bool) -> String {
    if count_set {
        format!(" ({COUNT_VAR} is set, but no index)")
    } else if slurm_job {
        " (SLURM_JOB_ID is set: this Slurm job is not an array job; submit it with \
         sbatch --array=0-N-1)"
            .to_string()
    } else {
        String::new()
    }
}

/// A variable's value as a plain decimal number (no sign, no space).
fn number(var: &impl Fn(&str) -> Option<String>, name: &str) -> Result<Option<u64>, ShardError> {
    let Some(v) = var(name) else {
        return Ok(None);
    };
    if v.is_empty() || !v.bytes().all(|b| b.is_ascii_digit()) {
        return Err(ShardError::NotANumber {
            name: name.into(),
            value: v,
        });
    }
    v.parse().map(Some).map_err(|_| ShardError::TooLarge {
        name: name.into(),
        value: v,
    })
}

/// The shard of a Slurm array task, if `SLURM_ARRAY_TASK_ID` is set.
fn slurm(var: &impl Fn(&str) -> Option<String>) -> Result<Option<(u64, u64)>, ShardError> {
    let Some(id) = number(var, SLURM_ID)? else {
        if let Some(other) = [SLURM_COUNT, SLURM_MIN, SLURM_MAX, SLURM_STEP]
            .into_iter()
            .find(|v| var(v).is_some())
        {
            return Err(ShardError::SlurmPartial(other.into()));
        }
        return Ok(None);
    };
    let need = |name: &str| number(var, name)?.ok_or_else(|| ShardError::SlurmMissing(name.into()));
    let count = need(SLURM_COUNT)?;
    let min = need(SLURM_MIN)?;
    let step = number(var, SLURM_STEP)?.unwrap_or(1);
    if count == 0 || step == 0 {
        return Err(ShardError::SlurmZero { count, step });
    }
    let last = (count - 1)
        .checked_mul(step)
        .and_then(|span| span.checked_add(min));
    let max = number(var, SLURM_MAX)?.or(last);
    if last.is_none() || max != last {
        return Err(ShardError::Uneven {
            count,
            min,
            max,
            step,
        });
    }
    if id < min || (id - min) % step != 0 || (id - min) / step >= count {
        return Err(ShardError::NotAnId {
            id,
            min,
            last: last.unwrap_or(min),
            step,
        });
    }
    Ok(Some(((id - min) / step, count)))
}

/// The shard `--shard auto` means where the variables are as `var` gives
/// them (`None` for a variable not set): see the [module docs](self).
pub fn from_env(var: impl Fn(&str) -> Option<String>) -> Result<Auto, ShardError> {
    let given_count = number(&var, COUNT_VAR)?;
    if given_count == Some(0) {
        return Err(ShardError::ZeroCount);
    }
    let slurm = slurm(&var)?;
    if let (Some((_, n)), Some(c)) = (slurm, given_count)
        && n != c
    {
        return Err(ShardError::CountsDisagree { given: c, slurm: n });
    }
    let k8s = match number(&var, K8S_INDEX)? {
        None => None,
        Some(index) => {
            let count = given_count.ok_or(ShardError::K8sNoCount(index))?;
            if index >= count {
                return Err(ShardError::K8sIndex { index, count });
            }
            Some((index, count))
        }
    };
    match (slurm, k8s) {
        (Some(s), Some(k)) if s != k => Err(ShardError::EnginesDisagree { slurm: s, k8s: k }),
        (Some(s), _) => Ok(Auto {
            shard: s,
            source: format!(
                "Slurm array task {}={} of {SLURM_COUNT}={}",
                SLURM_ID,
                var(SLURM_ID).unwrap_or_default(),
                s.1
            ),
        }),
        (None, Some(k)) => Ok(Auto {
            shard: k,
            source: format!("Kubernetes {K8S_INDEX}={} of {COUNT_VAR}={}", k.0, k.1),
        }),
        (None, None) => Err(ShardError::NoEngine {
            count_set: given_count.is_some(),
            slurm_job: var("SLURM_JOB_ID").is_some(),
        }),
    }
}

/// Parses a shard label strictly: `K/N` in plain decimal digits (no sign,
/// no space), `N ≥ 1`, `K < N`.
pub fn parse_shard_label(s: &str) -> Result<(u64, u64), ShardError> {
    let digits = |x: &str| !x.is_empty() && x.bytes().all(|b| b.is_ascii_digit());
    let bad = || ShardError::Label(s.into());
    let (k, n) = s.split_once('/').ok_or_else(bad)?;
    if !digits(k) || !digits(n) {
        return Err(bad());
    }
    let (k, n): (u64, u64) = (k.parse().map_err(|_| bad())?, n.parse().map_err(|_| bad())?);
    if n == 0 || k >= n {
        return Err(bad());
    }
    Ok((k, n))
}

/// Parses a `--shard` argument: `K/N` ([`parse_shard_label`])
/// or `auto`, resolved by `from_env` with `var`.
pub fn parse_arg(s: &str, var: impl Fn(&str) -> Option<String>) -> Result<Auto, ShardError> {
    if s == "auto" {
        from_env(var)
    } else {
        parse_shard_label(s).map(|shard| Auto {
            shard,
            source: "given".into(),
        })
    }
}

/// The generator index of a case line: the `INDEX` of its `name`
/// `TEST/CLASS/INDEX` (or `TEST/CLASS/INDEX/MEMBER`, a mesh group's
/// member; `MESH/CLASS/INDEX` for closest-hit cases), as `rayproof cases`
/// writes it; `None` when the line is not a JSON object or its name is
/// not of that form. `cases --shard K/N` writes the cases whose index `i`
/// has `i % N == K`, and `judge --shard K/N` judges the same claims: a
/// mesh group (one index) stays whole.
pub fn case_index(line: &str) -> Option<u64> {
    #[derive(serde::Deserialize)]
    struct Named<'a> {
        #[serde(borrow, default)]
        name: Option<std::borrow::Cow<'a, str>>,
    }
    let named: Named = serde_json::from_str(line).ok()?;
    name_parts(&named.name?).map(|(_, _, index)| index)
}

/// The parts of a name `TEST/CLASS/INDEX[/MEMBER]` (`MESH/CLASS/INDEX` for
/// closest-hit cases) as `rayproof cases` writes it: the test (or mesh),
/// the class and the index; `None` for a name of another form.
pub(crate) fn name_parts(name: &str) -> Option<(&str, &str, u64)> {
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    let mut parts = name.split('/');
    let (test, class, index) = (parts.next()?, parts.next()?, parts.next()?);
    let member_ok = match (parts.next(), parts.next()) {
        (None, _) => true,
        (Some(m), None) => digits(m),
        _ => false,
    };
    (member_ok && digits(index))
        .then(|| index.parse().ok())
        .flatten()
        .map(|i| (test, class, i))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env<'a>(vars: &'a [(&'a str, &'a str)]) -> impl Fn(&str) -> Option<String> + 'a {
        move |v| {
            vars.iter()
                .find(|(k, _)| *k == v)
                .map(|(_, x)| x.to_string())
        }
    }

    /// The variables sbatch sets for task `id` of `--array=min-max:step`.
    fn slurm_task(id: u64, min: u64, max: u64, step: u64) -> Vec<(String, String)> {
        let count = (max - min) / step + 1;
        [
            (SLURM_ID, id),
            (SLURM_MIN, min),
            (SLURM_MAX, max),
            (SLURM_STEP, step),
            (SLURM_COUNT, count),
        ]
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
    }

    fn shard_of(vars: &[(String, String)]) -> Result<(u64, u64), String> {
        let pairs: Vec<(&str, &str)> = vars.iter().map(|(k, v)| (&**k, &**v)).collect();
        from_env(env(&pairs))
            .map(|a| a.shard)
            .map_err(|e| e.to_string())
    }

    #[test]
    fn every_task_of_a_slurm_array_is_a_distinct_shard_of_its_count() {
        for (min, max, step) in [(0, 3, 1), (1, 8, 1), (0, 14, 2), (5, 5, 1), (3, 30, 9)] {
            let count = (max - min) / step + 1;
            let mut seen: Vec<u64> = (min..=max)
                .step_by(step as usize)
                .map(|id| {
                    let (k, n) = shard_of(&slurm_task(id, min, max, step)).unwrap();
                    assert_eq!(n, count, "--array={min}-{max}:{step}");
                    k
                })
                .collect();
            seen.sort_unstable();
            assert_eq!(
                seen,
                (0..count).collect::<Vec<_>>(),
                "--array={min}-{max}:{step}"
            );
        }
    }

    #[test]
    fn a_kubernetes_index_takes_its_count_from_the_count_variable() {
        let a = from_env(env(&[(K8S_INDEX, "2"), (COUNT_VAR, "5")])).unwrap();
        assert_eq!(a.shard, (2, 5));
        assert!(a.source.contains("JOB_COMPLETION_INDEX=2"), "{}", a.source);
        let e = from_env(env(&[(K8S_INDEX, "2")])).unwrap_err().to_string();
        assert!(e.contains(COUNT_VAR) && e.contains("completions"), "{e}");
        let e = from_env(env(&[(K8S_INDEX, "5"), (COUNT_VAR, "5")]))
            .unwrap_err()
            .to_string();
        assert!(e.contains("not below"), "{e}");
    }

    #[test]
    fn no_engine_variables_is_an_error_that_says_what_auto_reads() {
        let e = from_env(env(&[])).unwrap_err().to_string();
        assert!(
            e.contains(SLURM_ID) && e.contains(K8S_INDEX) && e.contains("--shard K/N"),
            "{e}"
        );
        let e = from_env(env(&[("SLURM_JOB_ID", "17")]))
            .unwrap_err()
            .to_string();
        assert!(e.contains("not an array job"), "{e}");
        let e = from_env(env(&[(COUNT_VAR, "4")])).unwrap_err().to_string();
        assert!(e.contains("no index"), "{e}");
    }

    #[test]
    fn values_that_are_not_plain_decimal_numbers_are_refused_by_name() {
        for bad in [
            "",
            "x",
            "-1",
            "+1",
            " 1",
            "1.0",
            "0x1",
            "99999999999999999999",
        ] {
            let e = from_env(env(&[(K8S_INDEX, bad), (COUNT_VAR, "4")]))
                .unwrap_err()
                .to_string();
            assert!(e.contains(K8S_INDEX), "{bad:?}: {e}");
            let mut vars = slurm_task(1, 0, 3, 1);
            vars[4].1 = bad.to_string();
            let e = shard_of(&vars).unwrap_err();
            assert!(e.contains(SLURM_COUNT), "{bad:?}: {e}");
        }
    }

    #[test]
    fn an_incomplete_or_unevenly_spaced_slurm_array_is_refused() {
        // --array=1,2,5: Slurm reports MIN 1, MAX 5, COUNT 3.
        let mut vars = slurm_task(2, 1, 3, 1);
        vars[2].1 = "5".into();
        let e = shard_of(&vars).unwrap_err();
        assert!(e.contains("not evenly spaced"), "{e}");
        // An ID off the array's steps, or past its end.
        assert!(shard_of(&slurm_task(3, 0, 6, 2)).is_err());
        let mut past = slurm_task(3, 0, 3, 1);
        past[0].1 = "4".into();
        assert!(shard_of(&past).unwrap_err().contains("not one of"));
        // A variable missing from the set.
        for missing in [SLURM_COUNT, SLURM_MIN] {
            let vars: Vec<_> = slurm_task(1, 0, 3, 1)
                .into_iter()
                .filter(|(k, _)| k != missing)
                .collect();
            let e = shard_of(&vars).unwrap_err();
            assert!(e.contains(missing), "{e}");
        }
        let e = from_env(env(&[(SLURM_COUNT, "4")]))
            .unwrap_err()
            .to_string();
        assert!(e.contains(SLURM_ID), "{e}");
        // A step or count of 0.
        let mut zero = slurm_task(0, 0, 3, 1);
        zero[3].1 = "0".into();
        assert!(shard_of(&zero).is_err());
    }

    #[test]
    fn both_engines_must_agree_and_the_count_variable_must_match_slurms() {
        let mut vars = slurm_task(2, 0, 3, 1);
        vars.push((K8S_INDEX.into(), "2".into()));
        vars.push((COUNT_VAR.into(), "4".into()));
        assert_eq!(shard_of(&vars), Ok((2, 4)));
        vars[5].1 = "1".into();
        let e = shard_of(&vars).unwrap_err();
        assert!(
            e.contains("disagree") && e.contains("2/4") && e.contains("1/4"),
            "{e}"
        );
        let mut vars = slurm_task(2, 0, 3, 1);
        vars.push((COUNT_VAR.into(), "8".into()));
        let e = shard_of(&vars).unwrap_err();
        assert!(e.contains("must agree"), "{e}");
        let e = from_env(env(&[(K8S_INDEX, "0"), (COUNT_VAR, "0")]))
            .unwrap_err()
            .to_string();
        assert!(e.contains("at least 1"), "{e}");
    }

    #[test]
    fn a_case_index_is_read_from_the_name_cases_writes() {
        use super::super::export::{Plan, case_lines};
        let plan = Plan {
            tests: vec!["barycentric".into(), "slab".into()],
            classes: vec!["mesh_fan".into(), "corner".into()],
            count: 6,
            ..Plan::default()
        };
        let whole = case_lines(&plan).unwrap();
        for n in [1, 2, 4] {
            for k in 0..n {
                let shard = case_lines(&Plan {
                    shard: (k, n),
                    ..plan.clone()
                })
                .unwrap();
                let picked: Vec<&String> = whole
                    .iter()
                    .filter(|l| case_index(l).unwrap() % n == k)
                    .collect();
                assert_eq!(picked, shard.iter().collect::<Vec<_>>(), "shard {k}/{n}");
            }
        }
        assert_eq!(case_index(r#"{"name":"slab/corner/12"}"#), Some(12));
        assert_eq!(case_index(r#"{"name":"bunny/spawn/7/3"}"#), Some(7));
        for bad in [
            r#"{"name":"mine"}"#,
            r#"{"name":"slab/corner/x"}"#,
            r#"{"name":"slab/corner/-1"}"#,
            r#"{"name":"slab/corner/1/2/3"}"#,
            r#"{"name":"slab/corner/1/"}"#,
            r#"{"name":5}"#,
            r#"{"query":"slab"}"#,
            "not json",
        ] {
            assert_eq!(case_index(bad), None, "{bad}");
        }
    }

    #[test]
    fn a_given_label_is_parsed_strictly_and_auto_reads_the_variables() {
        assert_eq!(parse_arg("1/3", env(&[])).unwrap().shard, (1, 3));
        assert!(parse_arg("3/3", env(&[])).is_err());
        assert!(parse_arg("Auto", env(&[])).is_err());
        let vars = [(K8S_INDEX, "0"), (COUNT_VAR, "2")];
        assert_eq!(parse_arg("auto", env(&vars)).unwrap().shard, (0, 2));
    }
}
