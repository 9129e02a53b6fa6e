//! Trains as moving forces: the universal dynamic trains HSLM-A1 … A10 of EN 1991-2
//! Annex E, and trains read from an axle table.
//!
//! **HSLM-A** (EN 1991-2:2003, Annex E, Table E.1 and Figure E.1). Every train has two
//! power cars, two end coaches and N intermediate coaches of length D on articulated
//! bogies of axle spacing d; every axle carries the point force P. From the first axle
//! (x = 0, positions in m behind it):
//! - the front power car: axles at 0, 3, 14, 17;
//! - the front end coach's own bogie: 20.525 and 20.525 + d (3.525 m after the power car);
//! - N + 1 shared bogies, centred at c₀ + k·D (k = 1 … N+1) with c₀ = 17 + 3.525/2 the
//!   coupling between power car and end coach, axles at the centre ± d/2;
//! - the rear end coach and power car: the mirror image about the train's middle.
//!
//! So a train has 2N + 14 axles and is 34 + 3.525 + (N + 2)·D long from its first to its
//! last axle. A test checks all ten against the axle files of an independent
//! railway-dynamics code (CALDINTAV's `trains/a01.def` … `a10.def`).

use serde::{Deserialize, Serialize};

/// One of the ten HSLM-A trains (`train = "HSLM-A1"` … `"HSLM-A10"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[allow(missing_docs)] // the standard's names
pub enum Hslm {
    #[serde(rename = "HSLM-A1")]
    A1,
    #[serde(rename = "HSLM-A2")]
    A2,
    #[serde(rename = "HSLM-A3")]
    A3,
    #[serde(rename = "HSLM-A4")]
    A4,
    #[serde(rename = "HSLM-A5")]
    A5,
    #[serde(rename = "HSLM-A6")]
    A6,
    #[serde(rename = "HSLM-A7")]
    A7,
    #[serde(rename = "HSLM-A8")]
    A8,
    #[serde(rename = "HSLM-A9")]
    A9,
    #[serde(rename = "HSLM-A10")]
    A10,
}

/// Table E.1 of one train.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HslmData {
    /// Number of intermediate coaches N.
    pub coaches: usize,
    /// Coach length D (m).
    pub coach_length: f64,
    /// Bogie axle spacing d (m).
    pub bogie_spacing: f64,
    /// Point force P of every axle (N).
    pub load: f64,
}

impl Hslm {
    /// All ten, A1 first.
    pub const ALL: [Hslm; 10] = [
        Hslm::A1,
        Hslm::A2,
        Hslm::A3,
        Hslm::A4,
        Hslm::A5,
        Hslm::A6,
        Hslm::A7,
        Hslm::A8,
        Hslm::A9,
        Hslm::A10,
    ];

    /// Its name, `HSLM-A1` … `HSLM-A10`.
    pub fn name(self) -> String {
        format!("HSLM-A{}", self as usize + 1)
    }

    /// Its row of Table E.1.
    pub fn data(self) -> HslmData {
        // (N, D (m), d (m), P (kN)) of EN 1991-2 Table E.1.
        const TABLE: [(usize, f64, f64, f64); 10] = [
            (18, 18.0, 2.0, 170.0),
            (17, 19.0, 3.5, 200.0),
            (16, 20.0, 2.0, 180.0),
            (15, 21.0, 3.0, 190.0),
            (14, 22.0, 2.0, 170.0),
            (13, 23.0, 2.0, 180.0),
            (13, 24.0, 2.0, 190.0),
            (12, 25.0, 2.5, 190.0),
            (11, 26.0, 2.0, 210.0),
            (11, 27.0, 2.0, 210.0),
        ];
        let (coaches, coach_length, bogie_spacing, kn) = TABLE[self as usize];
        HslmData {
            coaches,
            coach_length,
            bogie_spacing,
            load: kn * 1e3,
        }
    }

    /// The axles as (position m behind the first axle, load N), front to back.
    pub fn axles(self) -> Vec<(f64, f64)> {
        let HslmData {
            coaches: n,
            coach_length: dd,
            bogie_spacing: d,
            load,
        } = self.data();
        const GAP: f64 = 3.525; // power car to end coach (m)
        let power = [0.0, 3.0, 14.0, 17.0];
        let c0 = 17.0 + GAP / 2.0;
        let mut x: Vec<f64> = power.to_vec();
        x.extend([17.0 + GAP, 17.0 + GAP + d]);
        for k in 1..=n + 1 {
            let c = c0 + k as f64 * dd;
            x.extend([c - d / 2.0, c + d / 2.0]);
        }
        let c1 = c0 + (n + 2) as f64 * dd;
        x.extend([c1 - GAP / 2.0 - d, c1 - GAP / 2.0]);
        x.extend(power.iter().map(|p| c1 + GAP / 2.0 + p));
        x.into_iter().map(|x| (x, load)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// All ten trains against the axle files of an independent code (CALDINTAV, read as
    /// data into `tests/hslm_reference.json`): the same number of axles, positions to
    /// 1e-9 m (the files hold decimals, the rule binary floating point) and loads exactly.
    #[test]
    fn hslm_trains_match_an_independent_axle_table() {
        let text = include_str!("tests/hslm_reference.json");
        let refs: serde_json::Value = serde_json::from_str(text).unwrap();
        for t in Hslm::ALL {
            let r = &refs["trains"][t.name()];
            let pos: Vec<f64> = serde_json::from_value(r["positions_m"].clone()).unwrap();
            let load: Vec<f64> = serde_json::from_value(r["loads_n"].clone()).unwrap();
            let axles = t.axles();
            assert_eq!(axles.len(), pos.len(), "{}", t.name());
            assert_eq!(axles.len(), 2 * t.data().coaches + 14, "{}", t.name());
            for (k, ((x, p), (xr, pr))) in axles.iter().zip(pos.iter().zip(&load)).enumerate() {
                assert!((x - xr).abs() < 1e-9, "{} axle {k}: {x} vs {xr}", t.name());
                assert_eq!(p, pr, "{} axle {k}", t.name());
            }
            let d = t.data();
            let length = 34.0 + 3.525 + (d.coaches + 2) as f64 * d.coach_length;
            assert!((axles.last().unwrap().0 - length).abs() < 1e-9);
        }
        let names: Vec<String> = Hslm::ALL.iter().map(|t| t.name()).collect();
        for n in &names {
            let t: Hslm = serde_json::from_value(serde_json::json!(n)).unwrap();
            assert_eq!(&t.name(), n);
        }
        assert!(serde_json::from_value::<Hslm>(serde_json::json!("HSLM-A11")).is_err());
    }
}
