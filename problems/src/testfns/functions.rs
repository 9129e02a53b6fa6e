//! Definitions of F1–F23: formula, domain, optimum.

use std::f64::consts::{E, PI};

/// One of the 23 classical functions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[allow(missing_docs)] // F1..F23 are documented on `title` and in the module table.
pub enum Function {
    F1,
    F2,
    F3,
    F4,
    F5,
    F6,
    F7,
    F8,
    F9,
    F10,
    F11,
    F12,
    F13,
    F14,
    F15,
    F16,
    F17,
    F18,
    F19,
    F20,
    F21,
    F22,
    F23,
}

use Function::*;

const F14_A: [[f64; 25]; 2] = {
    let mut a = [[0.0; 25]; 2];
    let v = [-32.0, -16.0, 0.0, 16.0, 32.0];
    let mut j = 0;
    while j < 25 {
        a[0][j] = v[j % 5];
        a[1][j] = v[j / 5];
        j += 1;
    }
    a
};
const F15_A: [f64; 11] = [
    0.1957, 0.1947, 0.1735, 0.16, 0.0844, 0.0627, 0.0456, 0.0342, 0.0323, 0.0235, 0.0246,
];
const F15_B: [f64; 11] = [
    1.0 / 0.25,
    1.0 / 0.5,
    1.0,
    1.0 / 2.0,
    1.0 / 4.0,
    1.0 / 6.0,
    1.0 / 8.0,
    1.0 / 10.0,
    1.0 / 12.0,
    1.0 / 14.0,
    1.0 / 16.0,
];
const HART_C: [f64; 4] = [1.0, 1.2, 3.0, 3.2];
const HART3_A: [[f64; 3]; 4] = [
    [3.0, 10.0, 30.0],
    [0.1, 10.0, 35.0],
    [3.0, 10.0, 30.0],
    [0.1, 10.0, 35.0],
];
const HART3_P: [[f64; 3]; 4] = [
    [0.3689, 0.117, 0.2673],
    [0.4699, 0.4387, 0.747],
    [0.1091, 0.8732, 0.5547],
    [0.03815, 0.5743, 0.8828],
];
const HART6_A: [[f64; 6]; 4] = [
    [10.0, 3.0, 17.0, 3.5, 1.7, 8.0],
    [0.05, 10.0, 17.0, 0.1, 8.0, 14.0],
    [3.0, 3.5, 1.7, 10.0, 17.0, 8.0],
    [17.0, 8.0, 0.05, 10.0, 0.1, 14.0],
];
const HART6_P: [[f64; 6]; 4] = [
    [0.1312, 0.1696, 0.5569, 0.0124, 0.8283, 0.5886],
    [0.2329, 0.4135, 0.8307, 0.3736, 0.1004, 0.9991],
    [0.2348, 0.1451, 0.3522, 0.2883, 0.3047, 0.6650],
    [0.4047, 0.8828, 0.8732, 0.5743, 0.1091, 0.0381],
];
const SHEKEL_A: [[f64; 4]; 10] = [
    [4.0, 4.0, 4.0, 4.0],
    [1.0, 1.0, 1.0, 1.0],
    [8.0, 8.0, 8.0, 8.0],
    [6.0, 6.0, 6.0, 6.0],
    [3.0, 7.0, 3.0, 7.0],
    [2.0, 9.0, 2.0, 9.0],
    [5.0, 5.0, 3.0, 3.0],
    [8.0, 1.0, 8.0, 1.0],
    [6.0, 2.0, 6.0, 2.0],
    [7.0, 3.6, 7.0, 3.6],
];
const SHEKEL_C: [f64; 10] = [0.1, 0.2, 0.2, 0.4, 0.4, 0.6, 0.3, 0.7, 0.5, 0.5];

/// Schwefel 2.26's optimum per dimension: f(420.9687…) = −418.9829… .
const F8_X: f64 = 420.968_746_359_982;
const F8_F: f64 = -418.982_887_272_433_8;

fn u(x: f64, a: f64, k: f64, m: i32) -> f64 {
    if x > a {
        k * (x - a).powi(m)
    } else if x < -a {
        k * (-x - a).powi(m)
    } else {
        0.0
    }
}

/// SplitMix64 finaliser.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Uniform `[0, 1)` derived from the seed and the point's bits.
fn point_noise(x: &[f64], seed: u64) -> f64 {
    let h = x.iter().fold(mix(seed), |h, v| mix(h ^ v.to_bits()));
    (h >> 11) as f64 / (1u64 << 53) as f64
}

impl Function {
    /// All functions in order.
    pub const ALL: [Function; 23] = [
        F1, F2, F3, F4, F5, F6, F7, F8, F9, F10, F11, F12, F13, F14, F15, F16, F17, F18, F19, F20,
        F21, F22, F23,
    ];

    /// `"f1"` … `"f23"`.
    pub fn id(&self) -> &'static str {
        [
            "f1", "f2", "f3", "f4", "f5", "f6", "f7", "f8", "f9", "f10", "f11", "f12", "f13",
            "f14", "f15", "f16", "f17", "f18", "f19", "f20", "f21", "f22", "f23",
        ][*self as usize]
    }

    /// Readable alias, e.g. `"sphere"`.
    pub fn alias(&self) -> &'static str {
        [
            "sphere",
            "schwefel-2.22",
            "schwefel-1.2",
            "schwefel-2.21",
            "rosenbrock",
            "step",
            "quartic-noise",
            "schwefel-2.26",
            "rastrigin",
            "ackley",
            "griewank",
            "penalized-1",
            "penalized-2",
            "foxholes",
            "kowalik",
            "six-hump-camel",
            "branin",
            "goldstein-price",
            "hartmann-3",
            "hartmann-6",
            "shekel-5",
            "shekel-7",
            "shekel-10",
        ][*self as usize]
    }

    /// Name with formula.
    pub fn title(&self) -> &'static str {
        match self {
            F1 => "sphere: Σ x²",
            F2 => "Schwefel 2.22: Σ|x| + Π|x|",
            F3 => "Schwefel 1.2: Σ_i (Σ_{j≤i} x_j)²",
            F4 => "Schwefel 2.21: max |x_i|",
            F5 => "Rosenbrock: Σ 100(x_{i+1} − x_i²)² + (x_i − 1)²",
            F6 => "step: Σ ⌊x_i + 0.5⌋²",
            F7 => "quartic with noise: Σ i·x_i⁴ + rand[0,1)",
            F8 => "Schwefel 2.26: Σ −x sin(√|x|)",
            F9 => "Rastrigin: Σ x² − 10 cos(2πx) + 10",
            F10 => "Ackley",
            F11 => "Griewank: Σx²/4000 − Π cos(x_i/√i) + 1",
            F12 => "generalised penalised 1",
            F13 => "generalised penalised 2",
            F14 => "Shekel's foxholes (2-D)",
            F15 => "Kowalik (4-D)",
            F16 => "six-hump camel back (2-D)",
            F17 => "Branin (2-D)",
            F18 => "Goldstein–Price (2-D)",
            F19 => "Hartmann 3-D",
            F20 => "Hartmann 6-D",
            F21 => "Shekel m=5 (4-D)",
            F22 => "Shekel m=7 (4-D)",
            F23 => "Shekel m=10 (4-D)",
        }
    }

    /// F1–F13 take any dimension.
    pub fn is_scalable(&self) -> bool {
        (*self as usize) < 13
    }

    /// Fixed dimension of F14–F23.
    pub fn fixed_dim(&self) -> Option<usize> {
        match self {
            F14 | F16 | F17 | F18 => Some(2),
            F15 | F21 | F22 | F23 => Some(4),
            F19 => Some(3),
            F20 => Some(6),
            _ => None,
        }
    }

    /// Domain of variable `j`.
    pub fn bounds(&self, j: usize) -> (f64, f64) {
        match self {
            F1 | F3 | F4 | F6 => (-100.0, 100.0),
            F2 => (-10.0, 10.0),
            F5 => (-30.0, 30.0),
            F7 => (-1.28, 1.28),
            F8 => (-500.0, 500.0),
            F9 => (-5.12, 5.12),
            F10 => (-32.0, 32.0),
            F11 => (-600.0, 600.0),
            F12 | F13 => (-50.0, 50.0),
            F14 => (-65.536, 65.536),
            F15 | F16 => (-5.0, 5.0),
            F17 => [(-5.0, 10.0), (0.0, 15.0)][j],
            F18 => (-2.0, 2.0),
            F19 | F20 => (0.0, 1.0),
            F21 | F22 | F23 => (0.0, 10.0),
        }
    }

    /// Known global minimum in dimension `dim`.
    pub fn optimum_value(&self, dim: usize) -> f64 {
        match self {
            F8 => F8_F * dim as f64,
            F14 => 0.998_003_837_794_449_3,
            F15 => 3.074_859_878_056e-4,
            F16 => -1.031_628_453_489_877,
            F17 => 0.397_887_357_729_738,
            F18 => 3.0,
            F19 => -3.862_782_147_820_76,
            F20 => -3.322_368_011_391_339,
            F21 => -10.153_199_679_058_2,
            F22 => -10.402_940_566_818_7,
            F23 => -10.536_409_816_692_1,
            _ => 0.0,
        }
    }

    /// A point where the optimum is attained (to the published digits for F14–F23).
    pub fn optimum_point(&self, dim: usize) -> Vec<f64> {
        match self {
            F5 | F13 => vec![1.0; dim],
            F8 => vec![F8_X; dim],
            F12 => vec![-1.0; dim],
            F14 => vec![-31.978_333_455_4, -31.978_334_796_1],
            F15 => vec![
                0.192_833_452_08,
                0.190_836_257_03,
                0.123_117_296_37,
                0.135_765_999_03,
            ],
            F16 => vec![0.089_842_008_6, -0.712_656_403_0],
            F17 => vec![PI, 2.275],
            F18 => vec![0.0, -1.0],
            F19 => vec![0.114_614_34, 0.555_648_85, 0.852_546_99],
            F20 => vec![
                0.201_689_52,
                0.150_010_69,
                0.476_873_98,
                0.275_332_43,
                0.311_651_62,
                0.657_300_10,
            ],
            F21 => vec![
                4.000_037_152_7,
                4.000_133_277_5,
                4.000_037_152_4,
                4.000_133_274_7,
            ],
            F22 => vec![4.000_572_921, 4.000_689_363, 3.999_489_703, 3.999_606_160],
            F23 => vec![4.000_746_533, 4.000_592_933, 3.999_663_399, 3.999_509_799],
            _ => vec![0.0; dim],
        }
    }

    /// Value at `x`; `noise_seed` is used by F7 only.
    pub fn value(&self, x: &[f64], noise_seed: u64) -> f64 {
        let n = x.len() as f64;
        match self {
            F1 => x.iter().map(|v| v * v).sum(),
            F2 => {
                let s: f64 = x.iter().map(|v| v.abs()).sum();
                let p: f64 = x.iter().map(|v| v.abs()).product();
                s + p
            }
            F3 => {
                let mut acc = 0.0;
                x.iter()
                    .map(|v| {
                        acc += v;
                        acc * acc
                    })
                    .sum()
            }
            F4 => x.iter().fold(0.0, |m, v| f64::max(m, v.abs())),
            F5 => x
                .windows(2)
                .map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (w[0] - 1.0).powi(2))
                .sum(),
            F6 => x.iter().map(|v| (v + 0.5).floor().powi(2)).sum(),
            F7 => {
                let s: f64 = x
                    .iter()
                    .enumerate()
                    .map(|(i, v)| (i + 1) as f64 * v.powi(4))
                    .sum();
                s + point_noise(x, noise_seed)
            }
            F8 => x.iter().map(|v| -v * v.abs().sqrt().sin()).sum(),
            F9 => x
                .iter()
                .map(|v| v * v - 10.0 * (2.0 * PI * v).cos() + 10.0)
                .sum(),
            F10 => {
                let s1: f64 = x.iter().map(|v| v * v).sum::<f64>() / n;
                let s2: f64 = x.iter().map(|v| (2.0 * PI * v).cos()).sum::<f64>() / n;
                -20.0 * (-0.2 * s1.sqrt()).exp() - s2.exp() + 20.0 + E
            }
            F11 => {
                let s: f64 = x.iter().map(|v| v * v).sum::<f64>() / 4000.0;
                let p: f64 = x
                    .iter()
                    .enumerate()
                    .map(|(i, v)| (v / ((i + 1) as f64).sqrt()).cos())
                    .product();
                s - p + 1.0
            }
            F12 => {
                let y = |v: f64| 1.0 + (v + 1.0) / 4.0;
                let d = x.len();
                let first = 10.0 * (PI * y(x[0])).sin().powi(2);
                let mid: f64 = x
                    .windows(2)
                    .map(|w| (y(w[0]) - 1.0).powi(2) * (1.0 + 10.0 * (PI * y(w[1])).sin().powi(2)))
                    .sum();
                let last = (y(x[d - 1]) - 1.0).powi(2);
                let pen: f64 = x.iter().map(|&v| u(v, 10.0, 100.0, 4)).sum();
                PI / n * (first + mid + last) + pen
            }
            F13 => {
                let d = x.len();
                let first = (3.0 * PI * x[0]).sin().powi(2);
                let mid: f64 = x
                    .windows(2)
                    .map(|w| (w[0] - 1.0).powi(2) * (1.0 + (3.0 * PI * w[1]).sin().powi(2)))
                    .sum();
                let last = (x[d - 1] - 1.0).powi(2) * (1.0 + (2.0 * PI * x[d - 1]).sin().powi(2));
                let pen: f64 = x.iter().map(|&v| u(v, 5.0, 100.0, 4)).sum();
                0.1 * (first + mid + last) + pen
            }
            F14 => {
                let s: f64 = (0..25)
                    .map(|j| {
                        let d = (x[0] - F14_A[0][j]).powi(6) + (x[1] - F14_A[1][j]).powi(6);
                        1.0 / ((j + 1) as f64 + d)
                    })
                    .sum();
                1.0 / (1.0 / 500.0 + s)
            }
            F15 => F15_A
                .iter()
                .zip(F15_B)
                .map(|(a, b)| {
                    let num = x[0] * (b * b + x[1] * b);
                    let den = b * b + x[2] * b + x[3];
                    (a - num / den).powi(2)
                })
                .sum(),
            F16 => {
                let (a, b) = (x[0], x[1]);
                4.0 * a * a - 2.1 * a.powi(4) + a.powi(6) / 3.0 + a * b - 4.0 * b * b
                    + 4.0 * b.powi(4)
            }
            F17 => {
                let (a, b) = (x[0], x[1]);
                (b - 5.1 / (4.0 * PI * PI) * a * a + 5.0 / PI * a - 6.0).powi(2)
                    + 10.0 * (1.0 - 1.0 / (8.0 * PI)) * a.cos()
                    + 10.0
            }
            F18 => {
                let (a, b) = (x[0], x[1]);
                (1.0 + (a + b + 1.0).powi(2)
                    * (19.0 - 14.0 * a + 3.0 * a * a - 14.0 * b + 6.0 * a * b + 3.0 * b * b))
                    * (30.0
                        + (2.0 * a - 3.0 * b).powi(2)
                            * (18.0 - 32.0 * a + 12.0 * a * a + 48.0 * b - 36.0 * a * b
                                + 27.0 * b * b))
            }
            F19 => hartmann(x, &HART3_A, &HART3_P),
            F20 => hartmann(x, &HART6_A, &HART6_P),
            F21 => shekel(x, 5),
            F22 => shekel(x, 7),
            F23 => shekel(x, 10),
        }
    }
}

fn hartmann<const D: usize>(x: &[f64], a: &[[f64; D]; 4], p: &[[f64; D]; 4]) -> f64 {
    -(0..4)
        .map(|i| {
            let s: f64 = (0..D).map(|j| a[i][j] * (x[j] - p[i][j]).powi(2)).sum();
            HART_C[i] * (-s).exp()
        })
        .sum::<f64>()
}

fn shekel(x: &[f64], m: usize) -> f64 {
    -(0..m)
        .map(|i| {
            let d: f64 = (0..4).map(|j| (x[j] - SHEKEL_A[i][j]).powi(2)).sum();
            1.0 / (d + SHEKEL_C[i])
        })
        .sum::<f64>()
}
