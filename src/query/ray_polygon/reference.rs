//! The rug reference of ray vs polygon (the plane hit and projection in
//! rationals, then the 2D test's reference) and the independent oracles.

use super::*;

/// The exact plane hit and projection, before the 2D test.
#[derive(Debug, Clone, PartialEq)]
#[cfg(feature = "rug")]
pub struct ExactPlaneHit {
    /// Ray parameter of the plane hit.
    pub t: Rational,
    /// The hit point.
    pub point: QVec3,
    /// The dropped axis.
    pub axis: usize,
    /// The projected point.
    pub point2: QVec2,
    /// The projected polygon.
    pub polygon2: Vec<QVec2>,
    /// Whether `n_axis < 0` (the projection reverses orientation).
    pub flipped: bool,
    /// Whether the ray meets the front face (`n · D < 0`).
    pub front: bool,
}

/// Why the exact plane step found no hit: where the miss lies (`parallel`,
/// `degenerate`, or none for a plane hit outside the interval or a culled
/// back face) and, when the ray meets the plane, whether from the front.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneMiss {
    /// `parallel`, `degenerate`, or `None`.
    pub location: Option<Location>,
    /// `n · D < 0`, when `n · D ≠ 0`.
    pub front_face: Option<bool>,
}

/// Ray–plane intersection and projection, exactly (the rug reference).
#[cfg(feature = "rug")]
pub fn reference_plane<F: Real>(
    input: &InputOf<F>,
    cull: Cull,
) -> Result<ExactPlaneHit, PlaneMiss> {
    let v: Vec<QVec3> = input
        .polygon
        .vertices()
        .iter()
        .map(|&p| q3_of::<F>(p))
        .collect();
    let o = q3_of::<F>(input.ray.origin());
    let d = q3_of::<F>(input.ray.dir());
    let mut n: QVec3 = Default::default();
    for i in 0..v.len() {
        let c = cross3(&v[i], &v[(i + 1) % v.len()]);
        for k in 0..3 {
            n[k] += &c[k];
        }
    }
    let miss = |location, front_face| PlaneMiss {
        location,
        front_face,
    };
    if n.iter().all(|x| x.is_zero()) {
        return Err(miss(Some(Location::Degenerate), None));
    }
    let denom = dot3(&n, &d);
    if denom.is_zero() {
        return Err(miss(Some(Location::Parallel), None));
    }
    let front = denom.is_negative();
    if cull == Cull::Back && !front {
        return Err(miss(None, Some(false)));
    }
    let t = dot3(&n, &sub3(&v[0], &o)) / denom;
    let (tmin, tmax) = interval_of(&input.interval);
    if !in_interval(&t, &tmin, &tmax) {
        return Err(miss(None, Some(front)));
    }
    let point = axpy3(&o, &t, &d);
    let axis = dominant_axis(n.each_ref().map(|x| Rational::from(x.abs_ref())));
    let (i, j) = kept(axis);
    let point2 = [point[i].clone(), point[j].clone()];
    let polygon2 = v.iter().map(|p| [p[i].clone(), p[j].clone()]).collect();
    Ok(ExactPlaneHit {
        t,
        point,
        axis,
        point2,
        polygon2,
        flipped: n[axis].is_negative(),
        front,
    })
}

/// The rug reference's verdict under the given conventions.
#[cfg(feature = "rug")]
pub(crate) fn reference_of<F: Real>(
    input: &InputOf<F>,
    conventions: &crate::query::Conventions,
) -> ExactVerdict {
    reference_from(reference_plane(input, conventions.cull), input, conventions)
}

/// [`reference_of`] from the plane step's result (for callers that also
/// need it, as the campaign's margins do).
#[cfg(feature = "rug")]
pub(crate) fn reference_from<F: Real>(
    plane: Result<ExactPlaneHit, PlaneMiss>,
    input: &InputOf<F>,
    conventions: &crate::query::Conventions,
) -> ExactVerdict {
    let mut verdict = ExactVerdict::miss();
    let plane = match plane {
        Ok(p) => p,
        Err(m) => {
            verdict.location = m.location;
            verdict.front_face = m.front_face;
            return verdict;
        }
    };
    let e = crossing::reference_counts(&plane.point2, &plane.polygon2, conventions.tie);
    let inside = input.rule.inside(&e.counts);
    verdict.front_face = Some(plane.front);
    verdict.location = if e.at_vertex {
        Some(Location::Vertex)
    } else if e.on_boundary {
        Some(Location::Edge)
    } else if inside {
        Some(Location::Interior)
    } else {
        None
    };
    fill_counts(
        &mut verdict.winding,
        &mut verdict.crossings,
        input.rule,
        e.counts,
        plane.flipped,
    );
    verdict.hit = inside;
    if inside {
        verdict.t = Some(Fraction::from_rug(&plane.t));
    }
    verdict
}

/// The rug reference's verdict under the default conventions.
#[cfg(feature = "rug")]
pub fn exact_verdict(input: &Input) -> ExactVerdict {
    reference_of(input, &crate::query::Conventions::default())
}

/// The independent oracles of ray_polygon: the 2D step's tie rules against
/// an explicitly perturbed point, and on a triangle the barycentric
/// reference. Any message is a bug.
#[cfg(feature = "rug")]
pub(super) fn oracle_checks(i: &Input, exact: &ExactVerdict) -> Vec<String> {
    use crate::query::Tie;
    let mut problems = Vec::new();
    if let Ok(plane) = reference_plane(i, Cull::None) {
        let c = crossing::reference_counts(&plane.point2, &plane.polygon2, Tie::LeftDown).counts;
        let perturbed = crossing::perturbed_counts(&plane.point2, &plane.polygon2, Tie::LeftDown);
        if perturbed != Some(c) {
            problems.push(format!(
                "in the projection the tie rules give {} crossings (winding {}), the explicitly perturbed point {:?}",
                c.crossings, c.winding, perturbed
            ));
        }
    }
    if let [a, b, c] = i.polygon.vertices()
        && let Ok(triangle) = crate::geom::Triangle::new(*a, *b, *c)
    {
        let bary = crate::query::barycentric::exact_verdict(&crate::query::TriangleInput {
            ray: i.ray,
            interval: i.interval,
            triangle,
        });
        let on_boundary = matches!(exact.location, Some(Location::Edge | Location::Vertex));
        let same_hit = on_boundary || bary.hit == exact.hit;
        let same_t = !(bary.hit && exact.hit) || bary.t == exact.t;
        if bary.location != exact.location || !same_hit || !same_t {
            problems.push(format!(
                "exact ray_polygon on a triangle ({}) != exact barycentric ({})",
                exact.describe(),
                bary.describe()
            ));
        }
    }
    problems
}
