//! The checks every query gets, in the campaign and the fuzz targets: the
//! exact oracles against each other, the fast exact stage against the rug
//! reference, and every certified answer against the exact one.

use super::*;

pub use crate::verdict::CHECKED_CONVENTIONS;

/// The cross-checks against the rug reference (expensive): under every
/// convention the fast exact verdict (fractions included) and the robust
/// verdict (rounded) equal the reference's, and the reference oracles
/// agree with each other (`Query::oracle_checks`). Any message is a bug.
pub fn reference_checks(query: &Query, simple: bool) -> Vec<String> {
    let mut problems = Vec::new();
    let mut default_reference = None;
    for c in CHECKED_CONVENTIONS {
        let (p, reference) = reference_check_under(query, &c);
        problems.extend(p);
        default_reference.get_or_insert(reference);
    }
    let reference = default_reference.expect("at least one convention");
    problems.extend(query.oracle_checks(&reference, simple));
    problems
}

/// The cross-checks against the rug reference under one convention `c`:
/// the fast exact verdict (fractions included) and the robust verdict
/// (rounded) equal the reference's. Returns the problems and the
/// reference.
pub fn reference_check_under(query: &Query, c: &Conventions) -> (Vec<String>, ExactVerdict) {
    let mut problems = Vec::new();
    let reference = query.reference_with(c);
    let exact = query.exact_with(c);
    if exact != reference {
        problems.push(format!(
            "fast exact ({}) != rug reference ({}) under {c:?}: {exact:?} vs {reference:?}",
            exact.describe(),
            reference.describe(),
        ));
    }
    let robust = query.robust_with(c);
    if robust != reference.rounded::<f32>() {
        problems.push(format!(
            "robust {robust:?} != rug reference rounded {:?} under {c:?}",
            reference.rounded::<f32>()
        ));
    }
    (problems, reference)
}

/// The exact (robust) verdicts the forms of one query are judged against:
/// under the case's conventions, and under another tie rule for a form
/// that decides by its own (computed once, when first asked).
pub struct Truth<'q> {
    query: &'q Query,
    conventions: Conventions,
    robust: Robust,
    other: Vec<(Conventions, Robust)>,
    /// Each form's agreement once decided (a closest hit's can cost a
    /// second engine run, and the campaign asks it up to three times).
    agreed: Vec<(&'static str, Conventions, bool)>,
}

impl<'q> Truth<'q> {
    /// The truth of `query` under `conventions`, whose robust verdict is
    /// `robust`.
    pub fn new(query: &'q Query, conventions: Conventions, robust: Robust) -> Truth<'q> {
        Truth {
            query,
            conventions,
            robust,
            other: Vec::new(),
            agreed: Vec::new(),
        }
    }

    /// The robust verdict under the case's conventions.
    pub fn base(&self) -> &Robust {
        &self.robust
    }

    /// The robust verdict form `f` is judged against.
    pub(crate) fn for_form(&mut self, f: &FormVerdict) -> Robust {
        if f.judged_under == self.conventions {
            return self.robust;
        }
        if let Some((_, r)) = self.other.iter().find(|(c, _)| *c == f.judged_under) {
            return *r;
        }
        let r = self.query.robust_with(&f.judged_under);
        self.other.push((f.judged_under, r));
        r
    }

    /// Whether form `f` decides as the exact test does (under the
    /// conventions it is judged under).
    pub(crate) fn agrees(&mut self, f: &FormVerdict) -> bool {
        let known = self
            .agreed
            .iter()
            .find(|(form, c, _)| *form == f.form && *c == f.judged_under);
        if let Some(&(_, _, a)) = known {
            return a;
        }
        let r = self.for_form(f);
        let a = self.query.form_agrees(f, &r);
        self.agreed.push((f.form, f.judged_under, a));
        a
    }
}

/// The cheap invariant: no form is certified by its error bound yet
/// disagrees with the exact decision it is judged against.
pub fn certificate_checks(truth: &mut Truth, forms: &[FormVerdict]) -> Vec<String> {
    let mut problems = Vec::new();
    for f in forms {
        let r = truth.for_form(f);
        if f.certified && !truth.agrees(f) {
            problems.push(format!(
                "{} {} is certified by its error bound but says {} where exact says {}",
                f.precision,
                f.form,
                describe(f),
                describe_robust(&r)
            ));
        }
    }
    problems
}

/// Every invariant a query must satisfy, whatever its input: the fast
/// exact forms equal the rug reference, the reference oracles agree, and
/// no certified f32 answer is wrong. Returns the violations (empty when
/// all hold). This is what the fuzz targets and the corpus replay assert
/// on every query, and the campaign on every disagreement and a sample.
pub fn check_invariants(query: &Query, simple: bool) -> Vec<String> {
    let mut problems = reference_checks(query, simple);
    for c in CHECKED_CONVENTIONS {
        let mut truth = Truth::new(query, c, query.robust_with(&c));
        problems.extend(certificate_checks(&mut truth, &query.run_forms_with(&c)));
    }
    problems
}
