//! What the paper study tells an engineer to build: every design's out-of-sample
//! distribution, and the recommendation that ends the report.
//!
//! The rule: among the designs tuned at 90 km/h with 3% of the bridge mass (scenarios 1–3
//! by WOA and GA, Den Hartog, Warburton), the one least likely to exceed the NBR 7187 DAF
//! limit on fresh roads, ties broken by the 95% DAF. A design *meets the limit reliably*
//! when it exceeds it on at most 5% of the fresh roads (its 95% DAF is within the limit).
//! When none does and the robust design (three TMDs, 9% of the bridge mass) does on its
//! own validation sample, that is the recommendation; otherwise the report says plainly
//! that no design meets the limit reliably and names the least bad.

use std::fmt::Write as _;

use serde::Serialize;
use tmdopt_algorithms::stats::quantile;
use tmdopt_problems::bridge::config::TmdConfig;
use tmdopt_problems::bridge::model::system::Tmd;
use tmdopt_problems::bridge::objective::{Performance, Tuning};

use crate::text::number;

/// The largest share of fresh roads on which a design may exceed the limit and still
/// meet it "reliably".
pub const RELIABLE_SHARE: f64 = 0.05;

/// Median and 5%/95% quantiles.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Spread {
    /// Median.
    pub median: f64,
    /// 5% quantile.
    pub p05: f64,
    /// 95% quantile.
    pub p95: f64,
}

impl Spread {
    fn of(mut v: Vec<f64>) -> Self {
        v.sort_by(f64::total_cmp);
        Self {
            median: quantile(&v, 0.5),
            p05: quantile(&v, 0.05),
            p95: quantile(&v, 0.95),
        }
    }
}

/// A design on a validation sample.
#[derive(Debug, Clone, Serialize)]
pub struct OutOfSample {
    /// Sample size.
    pub samples: usize,
    /// d_max (mm); the same as `dynamic_max_mm`.
    pub d_max_mm: Spread,
    /// d_max (mm).
    pub dynamic_max_mm: Spread,
    /// DAF.
    pub daf: Spread,
    /// Share of samples with DAF above the code limit: the probability of exceeding it.
    pub share_above_limit: f64,
    /// Largest TMD stroke over every sample and TMD (mm).
    pub max_stroke_mm: f64,
    /// 95% quantile over samples of the largest TMD stroke (mm).
    pub stroke_p95_mm: f64,
    /// Samples in which a tyre lost contact (bilateral model: those values are doubtful).
    pub samples_contact_lost: usize,
}

impl OutOfSample {
    /// The summary of one design's performances on a sample, against the DAF `limit`.
    pub fn of(perf: &[Performance], limit: f64) -> Self {
        let d: Vec<f64> = perf.iter().map(|p| p.d_max * 1e3).collect();
        let daf: Vec<f64> = perf.iter().map(|p| p.daf).collect();
        let mut stroke: Vec<f64> = perf.iter().map(|p| p.max_stroke * 1e3).collect();
        stroke.sort_by(f64::total_cmp);
        let spread = Spread::of(d);
        Self {
            samples: perf.len(),
            d_max_mm: spread,
            dynamic_max_mm: spread,
            share_above_limit: daf.iter().filter(|x| **x > limit).count() as f64
                / perf.len().max(1) as f64,
            daf: Spread::of(daf),
            max_stroke_mm: stroke.last().copied().unwrap_or(0.0),
            stroke_p95_mm: quantile(&stroke, 0.95),
            samples_contact_lost: perf.iter().filter(|p| p.contact_lost()).count(),
        }
    }

    /// At most [`RELIABLE_SHARE`] of the samples above the limit.
    pub fn reliable(&self) -> bool {
        self.share_above_limit <= RELIABLE_SHARE
    }
}

/// A design the recommendation chooses from.
pub struct Candidate<'a> {
    /// Identifier (`s1-woa-90kmh`, `robust`).
    pub id: String,
    /// Display name.
    pub label: String,
    /// Its TMDs.
    pub tmds: &'a [Tmd],
    /// Their tuning.
    pub tuning: &'a [Tuning],
    /// On its validation sample.
    pub oos: &'a OutOfSample,
    /// What the validation sample is, for the report.
    pub sample: String,
}

/// The recommendation of `results.json`: `simulate --design results.json` simulates it.
#[derive(Debug, Clone, Serialize)]
pub struct Recommendation {
    /// The design's identifier among `runs` (or `robust`).
    pub id: String,
    /// Display name.
    pub design: String,
    /// The speed it is simulated at by `simulate --design` (m/s).
    pub speed: f64,
    /// The TMDs to build (node, mass kg, k N/m, c N·s/m).
    pub tmd: Vec<TmdConfig>,
    /// Total TMD mass over the bridge's mass.
    pub mass_ratio: f64,
    /// Each TMD's f = ω_TMD/ω₁.
    pub tmd_frequency_ratio: Vec<f64>,
    /// Each TMD's ζ.
    pub tmd_damping_ratio: Vec<f64>,
    /// Its validation.
    pub out_of_sample: OutOfSample,
    /// Whether it exceeds the limit on at most 5% of the samples.
    pub meets_limit_reliably: bool,
    /// The report's verdict in one sentence.
    pub statement: String,
}

fn key(c: &Candidate) -> (f64, f64) {
    (c.oos.share_above_limit, c.oos.daf.p95)
}

fn best<'b, 'a>(cands: &'b [Candidate<'a>]) -> Option<&'b Candidate<'a>> {
    cands.iter().min_by(|a, b| {
        key(a)
            .partial_cmp(&key(b))
            .unwrap_or(std::cmp::Ordering::Equal)
    })
}

/// Chooses the design (see the module doc) and writes the report's last section.
/// `main`: the 3%-mass designs; `robust`: the robust design, if the study ran it.
pub fn recommend(
    main: &[Candidate],
    robust: Option<&Candidate>,
    limit: f64,
    bridge_mass: f64,
    speed: f64,
) -> Option<(Recommendation, String)> {
    let best3 = best(main)?;
    let chosen = match robust {
        Some(r) if !best3.oos.reliable() && r.oos.reliable() => r,
        _ => best3,
    };
    let mass: f64 = chosen.tmds.iter().map(|t| t.mass).sum();
    let pct = |x: f64| format!("{:.0}%", x * 100.0);
    let o = chosen.oos;
    let statement = if o.reliable() {
        format!(
            "Build {}: it exceeds the DAF limit {} on {} of {}.",
            chosen.label,
            number(limit),
            pct(o.share_above_limit),
            chosen.sample
        )
    } else {
        format!(
            "No design meets the DAF limit {} reliably: the least bad, {}, exceeds it on {} of {} (the target is at most {}); more TMD mass, another layout or a stiffer deck is needed.",
            number(limit),
            chosen.label,
            pct(o.share_above_limit),
            chosen.sample,
            pct(RELIABLE_SHARE)
        )
    };
    let mut s = String::new();
    let _ = writeln!(s, "## Recommendation\n");
    let _ = writeln!(s, "**{statement}**\n");
    let _ = writeln!(
        s,
        "| TMD | node | mass (kg) | k (N/m) | c (N·s/m) | f = ω_TMD/ω₁ | ζ |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|");
    for (i, (t, u)) in chosen.tmds.iter().zip(chosen.tuning).enumerate() {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.6e} | {:.6e} | {} | {} |",
            i + 1,
            t.at,
            t.mass,
            t.k,
            t.c,
            number(u.frequency_ratio),
            number(u.damping_ratio)
        );
    }
    let _ = writeln!(
        s,
        "\nTotal TMD mass {} kg, {:.1}% of the bridge's {} kg. Out of sample ({}): d_max median {} mm, 95% {} mm; DAF median {}, 95% {}; probability of exceeding {}: {}; largest TMD stroke {} mm (95%: {} mm){}.\n",
        number(mass),
        mass / bridge_mass * 100.0,
        number(bridge_mass),
        chosen.sample,
        number(o.d_max_mm.median),
        number(o.d_max_mm.p95),
        number(o.daf.median),
        number(o.daf.p95),
        number(limit),
        pct(o.share_above_limit),
        number(o.max_stroke_mm),
        number(o.stroke_p95_mm),
        match o.samples_contact_lost {
            0 => String::new(),
            n => format!("; a tyre lost contact in {n} of {} samples", o.samples),
        }
    );
    let _ = writeln!(s, "k and c are in the units `simulate --tmd` takes, rounded to 7 digits; `tmdopt simulate --design results.json` simulates this design with its exact values.\n");
    if o.samples < 20 {
        let _ = writeln!(s, "With only {} validation roads the probability is coarse (steps of {:.0}%): a quick run checks the pipeline, not the design.\n", o.samples, 100.0 / o.samples.max(1) as f64);
    }
    if let Some(r) = robust {
        let m: f64 = r.tmds.iter().map(|t| t.mass).sum();
        let _ = writeln!(s, "The robust design uses {} × {} kg = {} kg, {:.0}% of the bridge mass, against 3% in scenarios 1–3: it is not a like-for-like comparison. On its own validation sample ({}) it exceeds the limit on {}.\n", r.tmds.len(), number(r.tmds[0].mass), number(m), m / bridge_mass * 100.0, r.sample, pct(r.oos.share_above_limit));
    }
    let _ = writeln!(s, "Rule: the least probability of exceeding the limit out of sample, then the lowest 95% DAF; \"reliably\" means on at most {} of the samples.", pct(RELIABLE_SHARE));
    let rec = Recommendation {
        id: chosen.id.clone(),
        design: chosen.label.clone(),
        speed,
        tmd: chosen.tmds.iter().map(|&t| TmdConfig::from(t)).collect(),
        mass_ratio: mass / bridge_mass,
        tmd_frequency_ratio: chosen.tuning.iter().map(|t| t.frequency_ratio).collect(),
        tmd_damping_ratio: chosen.tuning.iter().map(|t| t.damping_ratio).collect(),
        out_of_sample: o.clone(),
        meets_limit_reliably: o.reliable(),
        statement,
    };
    Some((rec, s))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn perf(d_max_mm: f64, daf: f64, stroke_mm: f64, min_force: f64) -> Performance {
        Performance {
            d_max: d_max_mm / 1e3,
            daf,
            max_acceleration: 1.0,
            max_deck_acceleration: None,
            max_stroke: stroke_mm / 1e3,
            tmd_max_stroke: vec![stroke_mm / 1e3],
            tmd_max_force: vec![1e4],
            min_contact_force: vec![min_force, 1e4],
            max_car_body_acceleration: None,
        }
    }

    /// Quantiles, the share above the limit, the stroke and contact counts, by hand: DAF
    /// 1.0..=2.0 in 11 steps, limit 1.25 → 1.3..=2.0, 8 of 11, above; median 1.5, 95% at position
    /// 9.5 → 1.95; 5% at 0.5 → 1.05.
    #[test]
    fn out_of_sample_statistics_by_hand() {
        let p: Vec<Performance> = (0..=10)
            .map(|i| {
                let daf = 1.0 + 0.1 * i as f64;
                perf(0.3 * daf, daf, i as f64, if i == 3 { -5.0 } else { 100.0 })
            })
            .collect();
        let o = OutOfSample::of(&p, 1.25);
        assert_eq!(o.samples, 11);
        assert!((o.share_above_limit - 8.0 / 11.0).abs() < 1e-15);
        assert!((o.daf.median - 1.5).abs() < 1e-12);
        assert!((o.daf.p95 - 1.95).abs() < 1e-12);
        assert!((o.daf.p05 - 1.05).abs() < 1e-12);
        assert!((o.d_max_mm.median - 0.45).abs() < 1e-12);
        assert_eq!(o.max_stroke_mm, 10.0);
        assert!((o.stroke_p95_mm - 9.5).abs() < 1e-12);
        assert_eq!(o.samples_contact_lost, 1);
        assert!(!o.reliable());
    }

    fn oos(share: f64, p95: f64) -> OutOfSample {
        let s = Spread {
            median: 1.0,
            p05: 1.0,
            p95,
        };
        OutOfSample {
            samples: 100,
            d_max_mm: s,
            dynamic_max_mm: s,
            daf: s,
            share_above_limit: share,
            max_stroke_mm: 1.0,
            stroke_p95_mm: 1.0,
            samples_contact_lost: 0,
        }
    }

    /// The rule of the module doc: least share above the limit, then least 95% DAF; the
    /// robust design only when no 3% design is reliable and it is; a plain statement when
    /// none is.
    #[test]
    fn the_recommendation_follows_its_rule() {
        let tmds = [Tmd {
            at: 18,
            mass: 4498.2,
            k: 2e7,
            c: 6e4,
        }];
        let big = [Tmd {
            mass: 13494.6,
            ..tmds[0]
        }];
        let tuning = [Tuning {
            frequency_ratio: 1.0,
            damping_ratio: 0.1,
        }];
        let (a, b, c) = (oos(0.20, 1.5), oos(0.10, 1.9), oos(0.10, 1.7));
        let cand = |id: &str, o| Candidate {
            id: id.into(),
            label: id.into(),
            tmds: &tmds,
            tuning: &tuning,
            oos: o,
            sample: "100 roads".into(),
        };
        let main = [cand("a", &a), cand("b", &b), cand("c", &c)];
        let (r, text) = recommend(&main, None, 1.281, 149940.0, 25.0).unwrap();
        assert_eq!(r.id, "c");
        assert!(!r.meets_limit_reliably);
        assert!(
            text.contains("No design meets the DAF limit 1.281 reliably"),
            "{text}"
        );
        assert!((r.mass_ratio - 0.03).abs() < 1e-4);

        let good = oos(0.02, 1.2);
        let robust = Candidate {
            tmds: &big,
            ..cand("robust", &good)
        };
        let (r, text) = recommend(&main, Some(&robust), 1.281, 149940.0, 25.0).unwrap();
        assert_eq!(r.id, "robust");
        assert!(r.meets_limit_reliably);
        assert!(text.contains("**Build robust"), "{text}");
        assert!(text.contains("9% of the bridge mass"), "{text}");

        let reliable = oos(0.04, 1.3);
        let main = [cand("a", &a), cand("d", &reliable)];
        let (r, _) = recommend(&main, Some(&robust), 1.281, 149940.0, 25.0).unwrap();
        assert_eq!(r.id, "d", "a reliable 3% design wins over 9% of mass");
        assert_eq!(r.tmd[0].k, 2e7);
        assert!(recommend(&[], None, 1.281, 1.0, 25.0).is_none());
    }
}
