//! A bounding-volume hierarchy over a mesh's triangles: binned
//! surface-area-heuristic splits, a leaf of at most [`MAX_LEAF`]
//! triangles, 32-byte nodes with f32 boxes.
//!
//! A node's box holds every triangle below it **exactly**: the box of a
//! triangle is the minimum and maximum of its vertex coordinates, rounded
//! outward to f32 (exact for an f32 mesh; for an f64 mesh the nearest f32
//! at or beyond each end, `±∞` past the f32 range). The hierarchy decides
//! nothing by itself: a traversal asks a box test whether a ray may meet a
//! box (`Bvh::traverse`), and is exact when that test is conservative
//! (it never answers "no" for a box the exact ray meets within the
//! interval). The exact engine walks it collapsed to four-wide nodes
//! ([`super::wide`], whose box test is the conservative one); the
//! textbook f32 closest hit walks it as it is.
//!
//! The triangles' vertices are copied into leaf order
//! (`Bvh::leaf_triangles`) so that a leaf's triangles are read from one
//! place, and `Bvh::prim` maps a leaf position back to the triangle's
//! index in the mesh.

use crate::arith::Real;
use crate::mesh::MeshOf;

/// The most triangles in a leaf.
pub const MAX_LEAF: usize = 4;
/// The deepest a hierarchy goes (the traversal stack's size).
pub const MAX_DEPTH: usize = 64;
/// Centroid bins of the SAH split.
const BINS: usize = 16;
/// Nodes of more triangles than this are split along one axis only.
const LARGE_NODE: usize = 1024;

/// A node: its box and either two children (`count == 0`: children
/// `first` and `first + 1`) or a leaf of `count` triangles at leaf
/// positions `first..first + count`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C)]
pub struct Node {
    /// Lower corner.
    pub min: [f32; 3],
    /// Upper corner.
    pub max: [f32; 3],
    /// First child, or first leaf position.
    pub first: u32,
    /// Triangles in the leaf; 0 for an inner node.
    pub count: u32,
}

/// The hierarchy: nodes (the root first), and the triangles in leaf order.
#[derive(Debug, Clone)]
pub struct BvhOf<F: Real> {
    nodes: Vec<Node>,
    prims: Vec<u32>,
    triangles: Vec<[F::V3; 3]>,
}

/// The hierarchy of an f32 mesh.
pub type Bvh = BvhOf<f32>;

/// The f32 at or below `x`.
fn down(x: f64) -> f32 {
    let y = x as f32;
    if f64::from(y) > x { y.next_down() } else { y }
}

/// The f32 at or above `x`.
fn up(x: f64) -> f32 {
    let y = x as f32;
    if f64::from(y) < x { y.next_up() } else { y }
}

#[derive(Clone, Copy)]
struct Item {
    min: [f32; 3],
    max: [f32; 3],
    centre: [f32; 3],
    prim: u32,
}

#[derive(Clone, Copy)]
struct Bounds {
    min: [f32; 3],
    max: [f32; 3],
}

impl Bounds {
    const EMPTY: Bounds = Bounds {
        min: [f32::INFINITY; 3],
        max: [f32::NEG_INFINITY; 3],
    };
    fn grow(&mut self, min: &[f32; 3], max: &[f32; 3]) {
        for k in 0..3 {
            self.min[k] = self.min[k].min(min[k]);
            self.max[k] = self.max[k].max(max[k]);
        }
    }
    fn area(&self) -> f64 {
        let e: [f64; 3] =
            std::array::from_fn(|k| (f64::from(self.max[k]) - f64::from(self.min[k])).max(0.0));
        let a = e[0] * e[1] + e[1] * e[2] + e[2] * e[0];
        // Boxes past the f32 range: any finite, equal cost keeps the split
        // well defined.
        if a.is_finite() { a } else { f64::MAX / 4.0 }
    }
}

impl<F: Real> BvhOf<F> {
    /// Builds the hierarchy of `mesh` (the top levels' subtrees on all
    /// cores; the result does not depend on how many there are).
    pub(crate) fn build(mesh: &MeshOf<F>) -> BvhOf<F> {
        use rayon::prelude::*;
        // A small mesh on this thread: handing a few triangles to the
        // pool costs more than their boxes (the same result either way).
        let small = mesh.len() < SMALL_MESH;
        let mut items: Vec<Item> = if small {
            (0..mesh.len() as u32)
                .map(|prim| item(mesh, prim))
                .collect()
        } else {
            (0..mesh.len() as u32)
                .into_par_iter()
                .map(|prim| item(mesh, prim))
                .collect()
        };
        let nodes = build_par(&mut items, 0, 0);
        let prims: Vec<u32> = items.iter().map(|it| it.prim).collect();
        let triangles = if small {
            prims.iter().map(|&p| mesh.triangle(p)).collect()
        } else {
            prims.par_iter().map(|&p| mesh.triangle(p)).collect()
        };
        BvhOf {
            nodes,
            prims,
            triangles,
        }
    }

    /// The nodes, the root first.
    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }

    /// The mesh index of the triangle at leaf position `k`.
    #[inline]
    pub(crate) fn prim(&self, k: usize) -> u32 {
        self.prims[k]
    }

    /// The triangles' vertices in leaf order.
    #[inline]
    pub(crate) fn leaf_triangles(&self) -> &[[F::V3; 3]] {
        &self.triangles
    }

    /// Bytes held (nodes, leaf order and the copied vertices).
    pub(crate) fn heap_bytes(&self) -> usize {
        self.nodes.capacity() * std::mem::size_of::<Node>()
            + self.prims.capacity() * 4
            + self.triangles.capacity() * std::mem::size_of::<[F::V3; 3]>()
    }

    /// Walks the hierarchy nearest box first. `enter(node)` is the box
    /// test: `Some(entry)` (an estimate of where the ray enters, for the
    /// order) when the ray may meet the box within the current interval,
    /// `None` when it certainly does not. `leaf(first, count)` visits a
    /// leaf's positions. Exact when `enter` is conservative.
    #[inline]
    pub(crate) fn traverse(
        &self,
        mut enter: impl FnMut(&Node) -> Option<f64>,
        mut leaf: impl FnMut(usize, usize),
    ) {
        if enter(&self.nodes[0]).is_none() {
            return;
        }
        let mut stack = [0u32; MAX_DEPTH + 1];
        let mut top = 1usize;
        while top > 0 {
            top -= 1;
            let node = &self.nodes[stack[top] as usize];
            if node.count > 0 {
                leaf(node.first as usize, node.count as usize);
                continue;
            }
            let (a, b) = (node.first as usize, node.first as usize + 1);
            let (ea, eb) = (enter(&self.nodes[a]), enter(&self.nodes[b]));
            match (ea, eb) {
                (Some(x), Some(y)) => {
                    let (near, far) = if x <= y { (a, b) } else { (b, a) };
                    stack[top] = far as u32;
                    stack[top + 1] = near as u32;
                    top += 2;
                }
                (Some(_), None) => {
                    stack[top] = a as u32;
                    top += 1;
                }
                (None, Some(_)) => {
                    stack[top] = b as u32;
                    top += 1;
                }
                (None, None) => {}
            }
        }
    }
}

/// A triangle's box (rounded outward to f32) and centroid.
fn item<F: Real>(mesh: &MeshOf<F>, prim: u32) -> Item {
    let v = mesh.triangle(prim);
    let mut min = [0f32; 3];
    let mut max = [0f32; 3];
    let mut centre = [0f32; 3];
    for k in 0..3 {
        let (a, b, c) = (v[0][k].to_f64(), v[1][k].to_f64(), v[2][k].to_f64());
        min[k] = down(a.min(b).min(c));
        max[k] = up(a.max(b).max(c));
        // Only for binning: any finite value does.
        let m = (a + b + c) / 3.0;
        centre[k] = if m.is_finite() {
            (m as f32).clamp(f32::MIN, f32::MAX)
        } else {
            0.0
        };
    }
    Item {
        min,
        max,
        centre,
        prim,
    }
}

/// The items' bounds and their centroids' bounds, in one pass.
fn bounds(items: &[Item]) -> (Bounds, Bounds) {
    let (mut b, mut c) = (Bounds::EMPTY, Bounds::EMPTY);
    for it in items {
        b.grow(&it.min, &it.max);
        c.grow(&it.centre, &it.centre);
    }
    (b, c)
}

/// Subtrees at least this large are built on their own thread.
const PARALLEL_ITEMS: usize = 1 << 15;

/// Meshes smaller than this are built on the calling thread alone (the
/// fuzz targets' meshes of a few triangles: the pool's round trip cost
/// them several times their build).
const SMALL_MESH: usize = 1 << 10;

/// The hierarchy of `items` (at leaf positions from `offset`), its root
/// first, children's indices relative to it: large subtrees built in
/// parallel and stitched.
fn build_par(items: &mut [Item], offset: usize, depth: usize) -> Vec<Node> {
    if items.len() < PARALLEL_ITEMS || depth + 2 >= MAX_DEPTH {
        return build_subtree(items, offset, depth);
    }
    let (b, c) = bounds(items);
    let mid = sah_split(items, &c).unwrap_or(items.len() / 2);
    let (left, right) = items.split_at_mut(mid);
    let (l, r) = rayon::join(
        || build_par(left, offset, depth + 1),
        || build_par(right, offset + mid, depth + 1),
    );
    // [root, left root, right root, the rest of the left, the rest of the
    // right]: children stay adjacent.
    let (nl, nr) = (l.len(), r.len());
    let map_l = |k: u32| if k == 0 { 1 } else { k + 2 };
    let map_r = |k: u32| if k == 0 { 2 } else { k + 2 + nl as u32 - 1 };
    let fix = |n: &Node, map: &dyn Fn(u32) -> u32| Node {
        first: if n.count == 0 { map(n.first) } else { n.first },
        ..*n
    };
    let mut nodes = Vec::with_capacity(1 + nl + nr);
    nodes.push(Node {
        min: b.min,
        max: b.max,
        first: 1,
        count: 0,
    });
    nodes.push(fix(&l[0], &map_l));
    nodes.push(fix(&r[0], &map_r));
    nodes.extend(l[1..].iter().map(|n| fix(n, &map_l)));
    nodes.extend(r[1..].iter().map(|n| fix(n, &map_r)));
    nodes
}

/// The hierarchy of `items` on one thread (a work list, root first).
fn build_subtree(items: &mut [Item], offset: usize, depth0: usize) -> Vec<Node> {
    let mut nodes = Vec::with_capacity(2 * items.len() / MAX_LEAF + 1);
    nodes.push(Node {
        min: [0.0; 3],
        max: [0.0; 3],
        first: 0,
        count: 0,
    });
    // Work list: (node, range of items, depth).
    let mut work = vec![(0usize, 0usize, items.len(), depth0)];
    while let Some((node, lo, hi, depth)) = work.pop() {
        let slice = &mut items[lo..hi];
        let (b, c) = bounds(slice);
        nodes[node].min = b.min;
        nodes[node].max = b.max;
        if slice.len() <= MAX_LEAF || depth + 1 >= MAX_DEPTH {
            nodes[node].first = (offset + lo) as u32;
            nodes[node].count = slice.len() as u32;
            continue;
        }
        // No useful SAH split (all centroids alike): halve.
        let mid = sah_split(slice, &c).unwrap_or(slice.len() / 2);
        let first = nodes.len();
        nodes[node].first = first as u32;
        nodes[node].count = 0;
        for _ in 0..2 {
            nodes.push(Node {
                min: [0.0; 3],
                max: [0.0; 3],
                first: 0,
                count: 0,
            });
        }
        work.push((first + 1, lo + mid, hi, depth + 1));
        work.push((first, lo, lo + mid, depth + 1));
    }
    nodes
}

/// The binned SAH split of `items` (within bounds `b`): partitions them
/// at the cheapest of the bin planes (area × count on each side) and
/// returns the size of the first part, or `None` when their centroids
/// cannot be told apart on any axis.
fn sah_split(items: &mut [Item], centroids: &Bounds) -> Option<usize> {
    let (cmin, cmax) = (centroids.min, centroids.max);
    // Per axis: the lower end and BINS / extent (0 where the centroids
    // cannot be told apart on that axis).
    let mut lo = [0f64; 3];
    let mut scale = [0f64; 3];
    for k in 0..3 {
        let (l, h) = (f64::from(cmin[k]), f64::from(cmax[k]));
        let extent = h - l;
        lo[k] = l;
        if extent.is_finite() && extent > 0.0 {
            scale[k] = BINS as f64 / extent;
        }
    }
    if scale == [0.0; 3] {
        return None;
    }
    // Large nodes are binned along their centroids' longest axis only
    // (three times less work where most of the build's time goes); small
    // ones along all three.
    if items.len() > LARGE_NODE {
        let extent = |k: usize| f64::from(cmax[k]) - f64::from(cmin[k]);
        let longest = (0..3)
            .filter(|&k| scale[k] != 0.0)
            .max_by(|&a, &b| extent(a).total_cmp(&extent(b)))
            .expect("some axis has an extent");
        for (k, s) in scale.iter_mut().enumerate() {
            if k != longest {
                *s = 0.0;
            }
        }
    }
    let bin = |c: f32, k: usize| -> usize {
        (((f64::from(c) - lo[k]) * scale[k]) as usize).min(BINS - 1)
    };
    let mut counts = [[0usize; BINS]; 3];
    let mut boxes = [[Bounds::EMPTY; BINS]; 3];
    let mut axes = [0usize; 3];
    let mut m = 0;
    for (k, &s) in scale.iter().enumerate() {
        if s != 0.0 {
            axes[m] = k;
            m += 1;
        }
    }
    for it in items.iter() {
        for &k in &axes[..m] {
            let b = bin(it.centre[k], k);
            counts[k][b] += 1;
            boxes[k][b].grow(&it.min, &it.max);
        }
    }
    let n = items.len();
    let mut best: Option<(f64, usize, usize)> = None; // (cost, axis, bin)
    for axis in 0..3 {
        if scale[axis] == 0.0 {
            continue;
        }
        // Sweep: area × count on each side of every plane.
        let mut left_cost = [0f64; BINS];
        let mut acc = Bounds::EMPTY;
        let mut count = 0;
        for k in 0..BINS - 1 {
            acc.grow(&boxes[axis][k].min, &boxes[axis][k].max);
            count += counts[axis][k];
            left_cost[k] = if count > 0 {
                acc.area() * count as f64
            } else {
                0.0
            };
        }
        let mut acc = Bounds::EMPTY;
        let mut count = 0;
        for k in (1..BINS).rev() {
            acc.grow(&boxes[axis][k].min, &boxes[axis][k].max);
            count += counts[axis][k];
            if count == 0 || count == n {
                continue;
            }
            let cost = left_cost[k - 1] + acc.area() * count as f64;
            if best.is_none_or(|(c, _, _)| cost < c) {
                best = Some((cost, axis, k));
            }
        }
    }
    let (_, axis, split) = best?;
    let mut i = 0;
    let mut j = items.len();
    while i < j {
        if bin(items[i].centre[axis], axis) < split {
            i += 1;
        } else {
            j -= 1;
            items.swap(i, j);
        }
    }
    (i > 0 && i < items.len()).then_some(i)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    fn grid_mesh(n: u32) -> MeshOf<f32> {
        let mut v = Vec::new();
        let mut t = Vec::new();
        for j in 0..=n {
            for i in 0..=n {
                v.push(Vec3::new(
                    i as f32,
                    j as f32,
                    ((i * 7 + j * 3) % 5) as f32 * 0.25,
                ));
            }
        }
        for j in 0..n {
            for i in 0..n {
                let a = j * (n + 1) + i;
                t.push([a, a + 1, a + n + 2]);
                t.push([a, a + n + 2, a + n + 1]);
            }
        }
        MeshOf::new(v, t).unwrap()
    }

    #[test]
    fn every_triangle_is_in_one_leaf_inside_every_box_above_it() {
        let mesh = grid_mesh(20);
        let bvh = Bvh::build(&mesh);
        let mut seen = vec![0u32; mesh.len()];
        fn walk(
            bvh: &Bvh,
            mesh: &MeshOf<f32>,
            node: usize,
            path: &mut Vec<Node>,
            seen: &mut [u32],
            depth: usize,
        ) {
            let n = bvh.nodes()[node];
            path.push(n);
            assert!(depth < MAX_DEPTH);
            if n.count > 0 {
                assert!(n.count as usize <= MAX_LEAF);
                for k in n.first..n.first + n.count {
                    let prim = bvh.prim(k as usize);
                    seen[prim as usize] += 1;
                    for v in mesh.triangle(prim) {
                        for b in path.iter() {
                            for a in 0..3 {
                                assert!(b.min[a] <= v[a] && v[a] <= b.max[a]);
                            }
                        }
                    }
                    assert_eq!(bvh.leaf_triangles()[k as usize], mesh.triangle(prim));
                }
            } else {
                walk(bvh, mesh, n.first as usize, path, seen, depth + 1);
                walk(bvh, mesh, n.first as usize + 1, path, seen, depth + 1);
            }
            path.pop();
        }
        walk(&bvh, &mesh, 0, &mut Vec::new(), &mut seen, 0);
        assert!(seen.iter().all(|&s| s == 1));
    }

    #[test]
    fn f64_boxes_round_outward_past_the_f32_range() {
        let mesh = MeshOf::<f64>::new(
            vec![
                glam::DVec3::new(0.1, -1e300, 1e-300),
                glam::DVec3::new(0.3, 1e300, 2.0),
                glam::DVec3::new(0.2, 0.0, 1.0),
            ],
            vec![[0, 1, 2]],
        )
        .unwrap();
        let n = BvhOf::build(&mesh).nodes()[0];
        assert!(f64::from(n.min[0]) <= 0.1 && f64::from(n.max[0]) >= 0.3);
        assert_eq!((n.min[1], n.max[1]), (f32::NEG_INFINITY, f32::INFINITY));
        assert!(f64::from(n.min[2]) <= 1e-300 && n.min[2] >= 0.0);
    }
}
