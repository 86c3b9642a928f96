//! The exact engine's hierarchy: the binary one ([`super::bvh`])
//! collapsed to nodes of up to [`WIDTH`] children, whose f32 boxes are
//! stored side by side (one lane each) and tested at once in f64 lanes
//! ([`WideRay`]: one AVX2 register where the processor has it), and whose
//! leaves' triangles are stored as the batch triangle test's lanes.
//!
//! Collapsing keeps every box of the binary hierarchy: a wide node's
//! lanes are binary nodes, each with the box built for it, so a lane's box
//! holds every triangle below it exactly, as there. The traversal is
//! exact when the box test is conservative (it never answers "no" for a
//! box the exact ray meets within the interval searched): the bound that
//! makes it so is derived at [`WideRay`] and tested at the boundary.

use super::bvh::{BvhOf, MAX_DEPTH, MAX_LEAF, Node};
use crate::arith::Real;
use crate::arith::lanes::{Kernel, LaneMask, Lanes, Spread, dispatch};
use crate::arith::real::v3_f64;
use crate::query::triangle::batch::{self, Hits, TriangleRay, Triangles};

/// Children of a wide node.
pub const WIDTH: usize = 4;

/// The `first` of an empty lane.
const EMPTY: u32 = u32::MAX;

/// A node of up to [`WIDTH`] children: per lane a box and either an
/// inner node (`count == 0`: the wide node at index `first`) or a leaf,
/// held in `count` chunks of at most [`MAX_LEAF`] triangles from chunk
/// `first` on; an empty lane (from `occupied` on) has `first == EMPTY`.
#[derive(Debug, Clone, Copy)]
#[repr(C, align(64))]
pub struct WideNode {
    /// Lower corners, `[axis][lane]`.
    min: [[f32; WIDTH]; 3],
    /// Upper corners, `[axis][lane]`.
    max: [[f32; WIDTH]; 3],
    first: [u32; WIDTH],
    count: [u32; WIDTH],
    /// Lanes in use: the first `occupied`.
    occupied: u8,
}

impl WideNode {
    const EMPTY: WideNode = WideNode {
        min: [[f32::INFINITY; WIDTH]; 3],
        max: [[f32::NEG_INFINITY; WIDTH]; 3],
        first: [EMPTY; WIDTH],
        count: [0; WIDTH],
        occupied: 0,
    };
}

/// A leaf chunk's triangles as lanes: `[vertex][axis][lane]`.
type LeafLanes<T> = [[[T; MAX_LEAF]; 3]; 3];

/// The leaf chunks' triangles as lanes, in the mesh's precision (read by
/// the batch triangle test directly, without a copy a leaf).
#[derive(Debug, Clone)]
enum Leaves {
    F32(Vec<LeafLanes<f32>>),
    F64(Vec<LeafLanes<f64>>),
}

/// The wide hierarchy (the root first) and its leaves' triangles.
#[derive(Debug, Clone)]
pub struct Wide {
    nodes: Vec<WideNode>,
    /// Per chunk: its first leaf position and how many triangles.
    chunks: Vec<(u32, u32)>,
    leaves: Leaves,
}

/// A box's surface area (the collapse opens the largest child first).
fn area(n: &Node) -> f64 {
    let e: [f64; 3] = std::array::from_fn(|k| f64::from(n.max[k]) - f64::from(n.min[k]));
    let a = e[0] * e[1] + e[1] * e[2] + e[2] * e[0];
    if a.is_finite() { a } else { f64::MAX }
}

impl Wide {
    /// The binary hierarchy `bvh` collapsed: each wide node takes a binary
    /// node's two children and opens the inner child of largest area until
    /// it holds [`WIDTH`] lanes or only leaves.
    pub(crate) fn of<F: Real>(bvh: &BvhOf<F>) -> Wide {
        let bin = bvh.nodes();
        let mut nodes = Vec::with_capacity(bin.len() / (WIDTH - 1) + 1);
        let mut chunks = Vec::with_capacity(bvh.leaf_triangles().len() / 2 + 1);
        // A root that is a leaf (a mesh of a few triangles) is the root's
        // only lane.
        let lanes = if bin[0].count > 0 {
            vec![0]
        } else {
            vec![bin[0].first as usize, bin[0].first as usize + 1]
        };
        collapse(bin, lanes, &mut nodes, &mut chunks);
        let tris = bvh.leaf_triangles();
        // The batch form's own constructor (unused lanes repeat the last
        // triangle), kept as f64 lanes or narrowed below.
        let lanes_of = |&(first, len): &(u32, u32)| -> LeafLanes<f64> {
            let first = first as usize;
            Triangles::<MAX_LEAF>::from_fn(len as usize, |k| tris[first + k].map(v3_f64::<F>))
                .vertices
        };
        let leaves = if F::PRECISION == f32::MANTISSA_DIGITS {
            // Exact: the coordinates are f32 values.
            Leaves::F32(
                chunks
                    .iter()
                    .map(|c| lanes_of(c).map(|v| v.map(|a| a.map(|x| x as f32))))
                    .collect(),
            )
        } else {
            Leaves::F64(chunks.iter().map(lanes_of).collect())
        };
        Wide {
            nodes,
            chunks,
            leaves,
        }
    }

    /// Chunk `c`'s first leaf position and number of triangles.
    #[inline]
    pub(crate) fn chunk(&self, c: usize) -> (usize, usize) {
        let (first, len) = self.chunks[c];
        (first as usize, len as usize)
    }

    /// The batch robust triangle test of `ray` against chunk `c`'s
    /// triangles (lane `k`: leaf position `chunk(c).0 + k`), `t` rounded
    /// to `P`.
    #[inline]
    pub(crate) fn leaf_hits<P: Real>(&self, c: usize, ray: &TriangleRay) -> Hits<P, MAX_LEAF> {
        let len = self.chunks[c].1 as usize;
        match &self.leaves {
            Leaves::F32(l) => batch::one_ray_of::<P, _, MAX_LEAF>(ray, &l[c], len),
            Leaves::F64(l) => batch::one_ray_of::<P, _, MAX_LEAF>(ray, &l[c], len),
        }
    }

    /// The wide nodes, the root first.
    #[cfg(test)]
    fn nodes(&self) -> &[WideNode] {
        &self.nodes
    }

    /// Bytes held.
    pub(crate) fn heap_bytes(&self) -> usize {
        let leaves = match &self.leaves {
            Leaves::F32(l) => l.capacity() * std::mem::size_of::<LeafLanes<f32>>(),
            Leaves::F64(l) => l.capacity() * std::mem::size_of::<LeafLanes<f64>>(),
        };
        self.nodes.capacity() * std::mem::size_of::<WideNode>()
            + self.chunks.capacity() * 8
            + leaves
    }

    /// Walks the hierarchy nearest box first, over `[tmin, tmax]`.
    /// `leaf(first, count)` visits a leaf's chunks and returns the end
    /// of the interval still searched (at most the previous one); a box
    /// whose lower bound of entry lies beyond that end is not visited.
    /// Returns the boxes tested. Exact when [`WideRay::enter`] is
    /// conservative. The whole walk runs at the instruction set of the
    /// box test's lanes (one dispatch a ray, not one a node).
    #[inline]
    pub(crate) fn traverse(
        &self,
        ray: &WideRay,
        tmin: f64,
        tmax: f64,
        leaf: impl FnMut(usize, usize) -> f64,
    ) -> u64 {
        dispatch(&Walk {
            wide: self,
            ray,
            tmin,
            tmax,
            leaf: std::cell::RefCell::new(leaf),
        })
    }
}

/// [`Wide::traverse`] as a lane kernel.
struct Walk<'a, Leaf> {
    wide: &'a Wide,
    ray: &'a WideRay,
    tmin: f64,
    tmax: f64,
    leaf: std::cell::RefCell<Leaf>,
}

impl<Leaf: FnMut(usize, usize) -> f64> Kernel<WIDTH> for Walk<'_, Leaf> {
    type Out = u64;
    #[inline(always)]
    fn run<L: Lanes<WIDTH>>(&self) -> u64 {
        #[derive(Clone, Copy)]
        struct Entry {
            near: f64,
            first: u32,
            count: u32,
        }
        let (nodes, ray, tmin) = (&self.wide.nodes, self.ray, self.tmin);
        let mut leaf = self.leaf.borrow_mut();
        let mut end = self.tmax;
        let mut boxes = 0u64;
        // Each inner node visited replaces its entry by at most WIDTH.
        // Left uninitialised: a few kilobytes written a ray cost more than
        // a whole traversal of a coherent ray.
        let mut stack =
            [const { std::mem::MaybeUninit::<Entry>::uninit() }; (WIDTH - 1) * MAX_DEPTH + 1];
        stack[0].write(Entry {
            near: f64::NEG_INFINITY,
            first: 0,
            count: 0,
        });
        let mut top = 1usize;
        while top > 0 {
            top -= 1;
            // SAFETY: every entry below `top` has been written (the root
            // above, the others where `top` is raised below).
            let Entry { near, first, count } = unsafe { stack[top].assume_init() };
            if near > end {
                continue;
            }
            if count > 0 {
                end = (*leaf)(first as usize, count as usize);
                continue;
            }
            let node = &nodes[first as usize];
            let (near, mut hit) = enter::<L>(ray, node, tmin, end);
            boxes += u64::from(node.occupied);
            // The lanes met, farthest first, so that the nearest is popped
            // next.
            let mut met = [(0.0, 0usize); WIDTH];
            let mut n = 0;
            while hit != 0 {
                let lane = hit.trailing_zeros() as usize;
                hit &= hit - 1;
                let mut k = n;
                while k > 0 && met[k - 1].0 < near[lane] {
                    met[k] = met[k - 1];
                    k -= 1;
                }
                met[k] = (near[lane], lane);
                n += 1;
            }
            for &(near, lane) in &met[..n] {
                stack[top].write(Entry {
                    near,
                    first: node.first[lane],
                    count: node.count[lane],
                });
                top += 1;
            }
        }
        boxes
    }
}

/// Appends the wide node of the binary nodes `lanes` (and, first, its
/// index; then the wide nodes below it) and returns its index; a leaf's
/// triangles are appended to `chunks` in chunks of at most [`MAX_LEAF`].
fn collapse(
    bin: &[Node],
    mut lanes: Vec<usize>,
    out: &mut Vec<WideNode>,
    chunks: &mut Vec<(u32, u32)>,
) -> u32 {
    while lanes.len() < WIDTH {
        let Some(k) = (0..lanes.len())
            .filter(|&k| bin[lanes[k]].count == 0)
            .max_by(|&a, &b| area(&bin[lanes[a]]).total_cmp(&area(&bin[lanes[b]])))
        else {
            break;
        };
        let first = bin[lanes[k]].first as usize;
        lanes[k] = first;
        lanes.push(first + 1);
    }
    let index = out.len();
    out.push(WideNode::EMPTY);
    let mut w = WideNode::EMPTY;
    for (lane, &b) in lanes.iter().enumerate() {
        let n = &bin[b];
        for k in 0..3 {
            w.min[k][lane] = n.min[k];
            w.max[k][lane] = n.max[k];
        }
        if n.count > 0 {
            w.first[lane] = chunks.len() as u32;
            for start in (n.first..n.first + n.count).step_by(MAX_LEAF) {
                chunks.push((start, (n.first + n.count - start).min(MAX_LEAF as u32)));
            }
            w.count[lane] = chunks.len() as u32 - w.first[lane];
        } else {
            let children = vec![n.first as usize, n.first as usize + 1];
            w.first[lane] = collapse(bin, children, out, chunks);
        }
    }
    w.occupied = lanes.len() as u8;
    out[index] = w;
    index as u32
}

/// How an axis of a ray bounds its slab ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Axis {
    /// `t = (X − R) · (1/D)`, widened; `1/D > 0`.
    Rising,
    /// The same, `1/D < 0`: the upper corner is entered first.
    Falling,
    /// `D = 0`: the origin's coordinate against the box, exactly.
    Parallel,
    /// `1/D` is not a normal number: the axis bounds nothing.
    Unbounded,
}

/// The relative widening of a slab end (`8u`, `u = 2^-53`).
const WIDEN: f64 = 8.0 * crate::arith::filter::U64;
/// The absolute widening of a slab end (`2^-998`, far above the
/// subnormal errors).
const TINY_T: f64 = f64::MIN_POSITIVE * 16_777_216.0;

/// A ray prepared for the conservative box test of a wide node's lanes,
/// in f64 (AVX2 registers where the processor has them).
///
/// Per lane and axis the slab ends are `t = (X − R) · (1/D)`, three f64
/// roundings (`u = 2^-53`): the difference (exact when its result is
/// subnormal), the reciprocal (a normal number, or the axis is taken as
/// unbounded: a subnormal `1/D`, for `|D|` beyond `2^1022`, would carry a
/// relative error far beyond `u`), the product (relative `u` when normal,
/// `2^-1075` absolute when subnormal). So a finite computed end `c` of an
/// exact end `e` has `|c − e| ≤ γ₃|e| + 2^-1075` (`γ₃ = 3u/(1 − 3u)`).
///
/// The ends are widened once, after the axes: the computed near end
/// `n = max(tmin, c₀, c₁, c₂)` (a maximum rounds nothing) is `tmin`, which
/// is exact, or the computed end `c` of one axis, whose exact end `e` is
/// at most the exact near end; so the exact near end is at least
/// `n − γ₃|e| − 2^-1075 ≥ n − 3.01u|n| − 2^-1074`, and likewise the exact
/// far end at most `f + 3.01u|f| + 2^-1074` for the computed far end `f`.
/// The test compares `n − 8u|n| − τ` with `f + 8u|f| + τ` (`τ = 2^-998`):
/// each of those two operations rounds by at most `u` of its result, so
/// the moved ends are at least `6.9u|·| + τ/2` beyond the computed ones,
/// and so beyond the exact ones. A lane whose ends on an axis are not
/// finite (the difference or the product overflowing, a box end at `±∞`
/// for an f64 mesh) takes that axis as unbounded. The test may visit a
/// box the ray misses, never reject one it meets within `[tmin, tmax]`;
/// f32 inputs never overflow in f64.
#[derive(Debug, Clone, Copy)]
pub struct WideRay {
    origin: [f64; 3],
    inv: [f64; 3],
    axis: [Axis; 3],
}

impl WideRay {
    /// The ray from `origin` along `dir` (coordinates exact in f64).
    pub fn new(origin: [f64; 3], dir: [f64; 3]) -> WideRay {
        let inv = dir.map(|d| 1.0 / d);
        let axis = std::array::from_fn(|k| {
            if dir[k] == 0.0 {
                Axis::Parallel
            } else if !inv[k].is_normal() {
                Axis::Unbounded
            } else if inv[k] > 0.0 {
                Axis::Rising
            } else {
                Axis::Falling
            }
        });
        WideRay { origin, inv, axis }
    }

    /// Per lane: a lower bound of where the exact ray enters the lane's
    /// box within `[tmin, tmax]`, and (bit `lane`) whether it may meet it
    /// there (clear: it certainly does not, or the lane is empty).
    #[inline]
    pub fn enter(&self, node: &WideNode, tmin: f64, tmax: f64) -> ([f64; WIDTH], u32) {
        struct Enter<'a>(&'a WideRay, &'a WideNode, f64, f64);
        impl Kernel<WIDTH> for Enter<'_> {
            type Out = ([f64; WIDTH], u32);
            #[inline(always)]
            fn run<L: Lanes<WIDTH>>(&self) -> Self::Out {
                enter::<L>(self.0, self.1, self.2, self.3)
            }
        }
        dispatch(&Enter(self, node, tmin, tmax))
    }
}

/// [`WideRay::enter`] in lanes `L`.
#[inline(always)]
fn enter<L: Lanes<WIDTH>>(
    ray: &WideRay,
    node: &WideNode,
    tmin: f64,
    tmax: f64,
) -> ([f64; WIDTH], u32) {
    let (widen, tiny) = (L::splat(WIDEN), L::splat(TINY_T));
    let mut near = L::splat(tmin);
    let mut far = L::splat(tmax);
    let mut inside = L::Mask::first(usize::from(node.occupied));
    for k in 0..3 {
        let o = L::splat(ray.origin[k]);
        let (lo, hi): (L, L) = (node.min[k].lanes(), node.max[k].lanes());
        let (enter, leave) = match ray.axis[k] {
            Axis::Unbounded => continue,
            Axis::Parallel => {
                inside = inside & lo.le(o) & o.le(hi);
                continue;
            }
            Axis::Rising => (lo, hi),
            Axis::Falling => (hi, lo),
        };
        let inv = L::splat(ray.inv[k]);
        let (tn, tf) = ((enter - o) * inv, (leave - o) * inv);
        let finite = tn.finite() & tf.finite();
        near = L::select(finite, near.max(tn), near);
        far = L::select(finite, far.min(tf), far);
    }
    let near = near - near.abs() * widen - tiny;
    let far = far + far.abs() * widen + tiny;
    (near.to_array(), (inside & near.le(far)).bits())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::MeshOf;
    use glam::Vec3;

    fn unit_box() -> WideNode {
        let mut w = WideNode::EMPTY;
        for k in 0..3 {
            w.min[k][0] = 0.0;
            w.max[k][0] = 1.0;
        }
        w.first[0] = 0;
        w.count[0] = 1;
        w.occupied = 1;
        w
    }

    fn enters(o: [f64; 3], d: [f64; 3], tmin: f64, tmax: f64) -> bool {
        let (_, hit) = WideRay::new(o, d).enter(&unit_box(), tmin, tmax);
        assert_eq!(hit & !1, 0, "an empty lane is never met");
        hit == 1
    }

    #[test]
    fn the_box_test_keeps_a_box_touched_at_its_corner_or_face_and_drops_a_clear_miss() {
        let inf = f64::INFINITY;
        // Exactly through the corner (1, 1, 1), and exactly along a face.
        assert!(enters([2.0, 2.0, 2.0], [-1.0, -1.0, -1.0], 0.0, inf));
        assert!(enters([-1.0, 1.0, 0.5], [1.0, 0.0, 0.0], 0.0, inf));
        assert!(!enters([-1.0, 1.0 + 1e-6, 0.5], [1.0, 0.0, 0.0], 0.0, inf));
        // Grazing the edge x = 1, y = 1 diagonally.
        assert!(enters([0.0, 2.0, 0.5], [1.0, -1.0, 0.0], 0.0, inf));
        // Behind the origin, and beyond tmax; touching at exactly tmax.
        assert!(!enters([2.0, 0.5, 0.5], [1.0, 0.0, 0.0], 0.0, inf));
        assert!(!enters([-1.0, 0.5, 0.5], [1.0, 0.0, 0.0], 0.0, 0.5));
        assert!(enters([-1.0, 0.5, 0.5], [1.0, 0.0, 0.0], 0.0, 1.0));
        // Leaving at exactly tmin.
        assert!(enters([-1.0, 0.5, 0.5], [1.0, 0.0, 0.0], 2.0, inf));
        assert!(!enters([-1.0, 0.5, 0.5], [1.0, 0.0, 0.0], 2.0001, inf));
    }

    #[test]
    fn an_axis_whose_reciprocal_is_not_normal_bounds_nothing() {
        // 1/D subnormal (D near f64::MAX): the ray reaches the box at
        // about t = 6e-9, which a product with a subnormal 1/D could
        // misplace by far more than the widening.
        assert!(enters(
            [-1e300, 0.5, 0.5],
            [1.7e308, 0.0, 0.0],
            0.0,
            f64::INFINITY
        ));
        // An overflowing difference (an f64 origin beyond the box by
        // nearly f64::MAX): the axis bounds nothing, so not a miss.
        assert!(enters(
            [-1.7e308, 0.5, 0.5],
            [1.7e308, 0.0, 0.0],
            0.0,
            f64::INFINITY
        ));
    }

    /// Whether the exact ray meets the closed box at some `t ≥ 0`, in
    /// rationals.
    #[cfg(feature = "rug")]
    fn exact_meets(o: [f32; 3], d: [f32; 3], lo: [f32; 3], hi: [f32; 3]) -> bool {
        use rug::Rational;
        let q = |x: f32| Rational::from_f64(f64::from(x)).expect("finite");
        let mut near = Rational::new();
        let mut far: Option<Rational> = None;
        for k in 0..3 {
            if d[k] == 0.0 {
                if o[k] < lo[k] || o[k] > hi[k] {
                    return false;
                }
                continue;
            }
            let t = |x: f32| (q(x) - q(o[k])) / q(d[k]);
            let (a, b) = (t(lo[k]), t(hi[k]));
            let (a, b) = if a <= b { (a, b) } else { (b, a) };
            if a > near {
                near = a;
            }
            if far.as_ref().is_none_or(|f| b < *f) {
                far = Some(b);
            }
        }
        far.is_none_or(|f| near <= f)
    }

    #[test]
    #[cfg(feature = "rug")]
    fn no_box_the_exact_ray_meets_is_rejected_on_rays_aimed_at_corners_and_edges() {
        // Rays from random f32 origins aimed at a box's corners, edges'
        // midpoints and faces, nudged by an ulp: the exact answer decides
        // and the f32 lanes may only err towards "maybe".
        let mut rng = crate::classes::Rng::new(7);
        let (mut met, mut kept_misses) = (0, 0);
        for _ in 0..4000 {
            let lo: [f32; 3] = std::array::from_fn(|_| (rng.unit() * 8.0 - 4.0) as f32);
            let hi: [f32; 3] = std::array::from_fn(|k| lo[k] + (rng.unit() * 3.0) as f32);
            let o: [f32; 3] = std::array::from_fn(|_| (rng.unit() * 40.0 - 20.0) as f32);
            let target: [f32; 3] = std::array::from_fn(|k| match rng.int(0, 2) {
                0 => lo[k],
                1 => hi[k],
                _ => (lo[k] + hi[k]) / 2.0,
            });
            let nudge = |x: f32, r: i64| match r {
                0 => x.next_up(),
                1 => x.next_down(),
                _ => x,
            };
            let d: [f32; 3] = std::array::from_fn(|k| nudge(target[k] - o[k], rng.int(0, 3)));
            if d == [0.0; 3] {
                continue;
            }
            let mut w = WideNode::EMPTY;
            for k in 0..3 {
                w.min[k][0] = lo[k];
                w.max[k][0] = hi[k];
            }
            w.first[0] = 0;
            w.occupied = 1;
            let ray = WideRay::new(o.map(f64::from), d.map(f64::from));
            let (_, hit) = ray.enter(&w, 0.0, f64::INFINITY);
            let (hit, exact) = (hit == 1, exact_meets(o, d, lo, hi));
            assert!(
                hit || !exact,
                "rejected a box the ray meets: {o:?} {d:?} {lo:?} {hi:?}"
            );
            met += usize::from(exact);
            kept_misses += usize::from(hit && !exact);
        }
        assert!(met > 1000, "{met} rays met their box");
        assert!(
            kept_misses < 400,
            "{kept_misses} misses kept: the test is too loose"
        );
    }

    #[test]
    fn collapsing_keeps_every_leaf_once_under_boxes_that_hold_it() {
        let mut v = Vec::new();
        let mut t = Vec::new();
        for j in 0..=30u32 {
            for i in 0..=30u32 {
                v.push(Vec3::new(
                    i as f32,
                    j as f32,
                    ((i * 7 + j * 3) % 5) as f32 * 0.25,
                ));
            }
        }
        for j in 0..30 {
            for i in 0..30 {
                let a = j * 31 + i;
                t.push([a, a + 1, a + 32]);
                t.push([a, a + 32, a + 31]);
            }
        }
        let mesh = MeshOf::<f32>::new(v, t).unwrap();
        let bvh = BvhOf::build(&mesh);
        let wide = Wide::of(&bvh);
        let mut seen = vec![0u32; mesh.len()];
        let mut full = 0;
        let mut stack = vec![0usize];
        while let Some(i) = stack.pop() {
            let w = &wide.nodes()[i];
            let lanes = usize::from(w.occupied);
            assert!(w.first[..lanes].iter().all(|&f| f != EMPTY));
            assert!(w.first[lanes..].iter().all(|&f| f == EMPTY));
            // A node is short of WIDTH lanes only when it has no inner
            // child left to open.
            let leaves = w.count[..lanes].iter().all(|&c| c > 0);
            assert!(
                lanes == WIDTH || leaves,
                "{lanes} lanes, an inner child unopened"
            );
            full += usize::from(lanes == WIDTH);
            for l in 0..WIDTH {
                if w.first[l] == EMPTY {
                    continue;
                }
                if w.count[l] == 0 {
                    stack.push(w.first[l] as usize);
                    continue;
                }
                let chunks = w.first[l] as usize..(w.first[l] + w.count[l]) as usize;
                let positions = chunks.flat_map(|c| {
                    let (first, len) = wide.chunk(c);
                    first..first + len
                });
                for p in positions {
                    let prim = bvh.prim(p);
                    seen[prim as usize] += 1;
                    for x in mesh.triangle(prim).map(|v| v.to_array()) {
                        for (k, x) in x.into_iter().enumerate() {
                            assert!(w.min[k][l] <= x && x <= w.max[k][l]);
                        }
                    }
                }
            }
        }
        assert!(seen.iter().all(|&s| s == 1));
        assert!(
            full * 3 > wide.nodes().len(),
            "{full} of {} nodes full",
            wide.nodes().len()
        );
    }
}
