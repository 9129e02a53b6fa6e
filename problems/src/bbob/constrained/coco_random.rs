//! COCO's own random generator (`coco_random.c`): a lagged Fibonacci generator with lags
//! 607 and 273 (Knuth, *The Art of Computer Programming* vol. 2, §3.2.2), seeded by a
//! 32-bit integer. Of the suites here only `bbob-constrained` uses it, to draw its
//! linear constraints; everything else uses the 2009 legacy generator.

use std::f64::consts::PI;

/// The long lag.
const LONG_LAG: usize = 607;
/// The short lag.
const SHORT_LAG: usize = 273;

/// The state of one stream, as `coco_random_state_t`.
#[derive(Debug, Clone)]
pub(super) struct CocoRandom {
    x: [f64; LONG_LAG],
    index: usize,
}

impl CocoRandom {
    /// A stream seeded by `seed` (COCO casts its `long` seeds with `(uint32_t)`). As in
    /// COCO, the seed table is filled by Knuth's multiplicative hash and the first
    /// number drawn is its entry 12, before the first lagged-Fibonacci pass.
    pub(super) fn new(seed: u32) -> Self {
        let mut x = [0.0; LONG_LAG];
        let mut s = seed;
        for (i, xi) in x.iter_mut().enumerate() {
            *xi = f64::from(s) / f64::from(u32::MAX);
            s = 1_812_433_253_u32
                .wrapping_mul(s ^ (s >> 30))
                .wrapping_add(i as u32 + 1);
        }
        Self { x, index: 12 }
    }

    /// One lagged-Fibonacci pass over the whole table.
    fn generate(&mut self) {
        let x = &mut self.x;
        for i in 0..SHORT_LAG {
            let mut t = x[i] + x[i + (LONG_LAG - SHORT_LAG)];
            if t >= 1.0 {
                t -= 1.0;
            }
            x[i] = t;
        }
        for i in SHORT_LAG..LONG_LAG {
            let mut t = x[i] + x[i - SHORT_LAG];
            if t >= 1.0 {
                t -= 1.0;
            }
            x[i] = t;
        }
        self.index = 0;
    }

    /// A uniform number in [0, 1) (`coco_random_uniform`).
    pub(super) fn uniform(&mut self) -> f64 {
        if self.index >= LONG_LAG {
            self.generate();
        }
        let v = self.x[self.index];
        self.index += 1;
        v
    }

    /// A standard normal number by Box–Muller from two uniforms, the cosine branch only
    /// (`coco_random_normal`).
    pub(super) fn normal(&mut self) -> f64 {
        let u1 = self.uniform();
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
    }
}
