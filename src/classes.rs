//! The toolkit a test's generator classes are written with: the seeded
//! generator ([`Rng`]), nudges by a few ulps, what a class builds
//! ([`Built`], with the exact placement it claims) and the class itself
//! ([`Class`]). The tests' own classes live in their folders
//! (`query/<test>/classes.rs`); the harness draws them.

use crate::geom::Ray;
use crate::verdict::Location;
use glam::Vec3;

/// A small, fast, seedable generator (SplitMix64).
#[derive(Debug, Clone)]
pub struct Rng(u64);

pub(crate) fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Self {
        Rng(mix(seed ^ 0x9e37_79b9_7f4a_7c15))
    }
    /// The stream of one case.
    pub fn for_case(seed: u64, test: &str, class: &str, index: u64) -> Self {
        let mut h = mix(seed);
        for b in test.bytes().chain([0]).chain(class.bytes()) {
            h = mix(h ^ u64::from(b));
        }
        Rng::new(mix(h ^ index))
    }
    /// The next 64 random bits.
    pub(crate) fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        mix(self.0)
    }
    /// Uniform in `[0, 1)`.
    pub(crate) fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform f32 in `[lo, hi)` (rounded).
    pub(crate) fn range(&mut self, lo: f32, hi: f32) -> f32 {
        (f64::from(lo) + self.unit() * (f64::from(hi) - f64::from(lo))) as f32
    }
    /// Uniform integer in `[lo, hi]`.
    pub(crate) fn int(&mut self, lo: i64, hi: i64) -> i64 {
        lo + (self.next_u64() % (hi - lo + 1) as u64) as i64
    }
    /// A fair coin.
    pub(crate) fn coin(&mut self) -> bool {
        self.next_u64() & 1 == 1
    }
    /// One of `items`.
    pub(crate) fn pick<T: Copy>(&mut self, items: &[T]) -> T {
        items[self.int(0, items.len() as i64 - 1) as usize]
    }
    /// A random vector with components in `[lo, hi)`.
    pub(crate) fn vec3(&mut self, lo: f32, hi: f32) -> Vec3 {
        Vec3::new(self.range(lo, hi), self.range(lo, hi), self.range(lo, hi))
    }
    /// A random integer grid point with components in `[lo, hi]`.
    pub(crate) fn grid3(&mut self, lo: i64, hi: i64) -> Vec3 {
        Vec3::new(
            self.int(lo, hi) as f32,
            self.int(lo, hi) as f32,
            self.int(lo, hi) as f32,
        )
    }
    /// A random point of the grid of spacing 2^-12 with components in
    /// `[lo, hi]`: sums of a few such values are exact in f32, products are not.
    pub(crate) fn fine3(&mut self, lo: i64, hi: i64) -> Vec3 {
        let mut c = || self.int(lo * 4096, hi * 4096) as f32 / 4096.0;
        Vec3::new(c(), c(), c())
    }
    /// A random unit-ish direction (not normalised exactly).
    pub(crate) fn direction(&mut self) -> Vec3 {
        loop {
            let v = self.vec3(-1.0, 1.0);
            if v.length_squared() > 0.01 {
                return v;
            }
        }
    }
}

/// The scales of the huge/tiny classes: far beyond 1 either way, where f32
/// products overflow or underflow.
pub(crate) const HUGE_TINY: [f32; 4] = [1e30, 1e-30, 3e25, 2e-25];

/// `x` moved by 1 to `max_ulps` representable steps, up or down.
pub(crate) fn nudge(rng: &mut Rng, x: f32, max_ulps: i64) -> f32 {
    let steps = rng.int(1, max_ulps);
    let up = rng.coin();
    (0..steps).fold(x, |y, _| if up { y.next_up() } else { y.next_down() })
}

/// Each component of `v`, with probability one half, nudged by a few ulps;
/// at least one component is nudged.
pub(crate) fn nudge3(rng: &mut Rng, v: Vec3, max_ulps: i64) -> Vec3 {
    let first = rng.int(0, 2) as usize;
    let mut out = v;
    for i in 0..3 {
        if i == first || rng.coin() {
            out[i] = nudge(rng, v[i], max_ulps);
        }
    }
    out
}

/// What a generator built: one input, or a group of inputs that share an
/// edge or vertex (a mesh), with what the class claims of it.
#[derive(Debug, Clone)]
pub struct Built<I> {
    /// The inputs (more than one for mesh groups).
    pub inputs: Vec<I>,
    /// For 2D inputs: the polygon is simple (no self-intersection), so
    /// crossing parity must equal `winding != 0`.
    pub simple: bool,
    /// The exact location the construction guarantees, if it claims one.
    pub claim: Option<Location>,
}

impl<I> Built<I> {
    /// One input, with what its class claims of it.
    pub(crate) fn one(input: I, claim: Option<Location>) -> Option<Self> {
        Some(Built {
            inputs: vec![input],
            simple: true,
            claim,
        })
    }
}

/// Which end of the interval `query::at_interval_end` moves to the hit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum End {
    /// `tmin = t`: the hit at exactly the interval's lower end.
    Min,
    /// `tmax = t`: the hit at exactly the interval's upper end.
    Max,
}

/// A named class of generated inputs.
pub struct Class<I: 'static> {
    /// The name used in reports and on the command line.
    pub name: &'static str,
    /// What the class builds and why it is hard.
    pub about: &'static str,
    /// The generator; `None` asks for another draw (a rejected sample).
    pub build: fn(&mut Rng) -> Option<Built<I>>,
}

/// The ray from `o` along `d`, if valid.
pub fn ray(o: Vec3, d: Vec3) -> Option<Ray> {
    Ray::new(o, d).ok()
}
