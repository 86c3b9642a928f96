//! The 2D tests' (crossing, winding) fuzz input (feature `fuzz`): a polygon, simple or not, and a point aimed at its vertices and edges, built from the
//! fuzzer's bytes with [`crate::fuzzing`]'s structure.

use crate::fuzzing::*;
use crate::geom::Polygon2;
use glam::Vec3;

/// The 2D targets' input.
#[derive(arbitrary::Arbitrary, Debug)]
pub struct PointFuzz {
    polygon: PolygonFuzz,
    aim: Aim,
}

pub(crate) fn point_input(p: PointFuzz) -> Option<(super::super::PointInput, bool)> {
    let (v, simple) = polygon2(p.polygon)?;
    if v.is_empty() {
        return None;
    }
    let v3: Vec<Vec3> = v.iter().map(|p| p.extend(0.0)).collect();
    let point = aim_point(p.aim, &v3).truncate();
    Some((
        super::super::PointInput::new(point, Polygon2::new(v).ok()?).ok()?,
        simple,
    ))
}
