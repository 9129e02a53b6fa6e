//! Detuning: the design with its TMDs' frequencies and damping scaled, as built TMDs
//! drift; and a design of several TMDs set against one TMD of the same total mass: Den Hartog's
//! tuning to the first mode at the design's node where that mode moves most, judged over
//! the same speeds, trains and detuning as the design (the comparison a multiple-TMD
//! design, a frequency spread, is made for: robustness against detuning).

use serde::Serialize;
use tmdopt_problems::bridge::model::beam::Beam;
use tmdopt_problems::bridge::model::classical::{antinode_design, Method};
use tmdopt_problems::bridge::model::system::Tmd;

use super::Responses;
use crate::text::number;

/// One detuned design.
#[derive(Debug, Clone, Serialize)]
pub struct DetuneRow {
    /// Frequency of every TMD relative to the design's.
    pub frequency_factor: f64,
    /// Damping of every TMD relative to the design's.
    pub damping_factor: f64,
    /// The judged response over the sweep (m/s² for rail, DAF for road).
    pub response: f64,
}

/// The (frequency, damping) factors of the detuned variants: frequency ±10 and ±20 % at
/// the design damping, damping ±25 and ±50 % at the design frequency.
pub(super) fn variants() -> Vec<(f64, f64)> {
    [0.8, 0.9, 1.1, 1.2]
        .iter()
        .map(|&f| (f, 1.0))
        .chain([0.5, 0.75, 1.25, 1.5].iter().map(|&c| (1.0, c)))
        .collect()
}

/// The largest judged response of design `at` over the speeds (`per_speed[s][design]`)
/// and its speed (m/s).
pub(super) fn worst(
    speeds: &[f64],
    per_speed: &[Vec<Responses>],
    at: usize,
    judged: &dyn Fn(&Responses) -> f64,
) -> (f64, f64) {
    speeds
        .iter()
        .zip(per_speed)
        .map(|(&v, r)| (judged(&r[at]), v))
        .fold(
            (f64::NEG_INFINITY, 0.0),
            |m, v| if v.0 > m.0 { v } else { m },
        )
}

/// The detuning rows of the design whose nominal is design `at` and whose `variants`
/// follow it, the nominal among them, in the order of the factors.
pub(super) fn rows(
    per_speed: &[Vec<Responses>],
    at: usize,
    variants: &[(f64, f64)],
    judged: &dyn Fn(&Responses) -> f64,
) -> Vec<DetuneRow> {
    let largest = |i: usize| {
        per_speed
            .iter()
            .map(|r| judged(&r[i]))
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let mut rows: Vec<DetuneRow> = std::iter::once((1.0, 1.0))
        .chain(variants.iter().copied())
        .enumerate()
        .map(|(k, (f, c))| DetuneRow {
            frequency_factor: f,
            damping_factor: c,
            response: largest(at + k),
        })
        .collect();
    rows.sort_by(|x, y| {
        (x.frequency_factor, x.damping_factor)
            .partial_cmp(&(y.frequency_factor, y.damping_factor))
            .expect("finite factors")
    });
    rows
}

/// One TMD of the design's total mass.
#[derive(Debug, Clone, Serialize)]
pub struct SingleTmd {
    /// How it is tuned: `den-hartog` (Den Hartog 1956, to the first mode).
    pub tuning: &'static str,
    /// Its node (1-based): of the design's nodes, where the first mode moves most.
    pub node: usize,
    /// Mass (kg): the design's total.
    pub mass: f64,
    /// Stiffness (N/m).
    pub k: f64,
    /// Damping (N·s/m).
    pub c: f64,
    /// The largest judged response over the speeds and its speed (m/s).
    pub worst: (f64, f64),
    /// The same detuned designs as the design's (`detuning`), in the same order.
    pub detuning: Vec<DetuneRow>,
}

/// The TMD to compare a design of `tmds` with: `None` for a design of one TMD, or when
/// no node of the design moves in the first mode.
pub(super) fn single_tmd(beam: &Beam, tmds: &[Tmd]) -> Option<Tmd> {
    if tmds.len() < 2 {
        return None;
    }
    let mass: f64 = tmds.iter().map(|t| t.mass).sum();
    let nodes: Vec<usize> = tmds.iter().map(|t| t.at).collect();
    antinode_design(beam, Method::DenHartog, mass, &nodes).map(Tmd::from)
}

/// The Markdown section: the design against the single TMD, detuned alike.
pub(super) fn markdown(s: &SingleTmd, design: &[DetuneRow], count: usize, unit: &str) -> String {
    let mut out = format!(
        "\n## Against one TMD of the same mass\n\nOne TMD of {} kg (the design's {count} TMDs together) at node {}, tuned by Den Hartog to the first mode (k = {} N/m, c = {} N·s/m): its largest response is {} {unit} at {} m/s. Both detuned alike:\n\n",
        number(s.mass),
        s.node,
        number(s.k),
        number(s.c),
        number(s.worst.0),
        number(s.worst.1),
    );
    out += &format!(
        "| frequency factor | damping factor | design ({count} TMDs) | one TMD |\n|---:|---:|---:|---:|\n"
    );
    for (d, o) in design.iter().zip(&s.detuning) {
        out += &format!(
            "| {} | {} | {} | {} |\n",
            number(d.frequency_factor),
            number(d.damping_factor),
            number(d.response),
            number(o.response)
        );
    }
    let spread = |rows: &[DetuneRow]| {
        let (lo, hi) = rows
            .iter()
            .filter(|r| r.damping_factor == 1.0)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), r| {
                (l.min(r.response), h.max(r.response))
            });
        hi / lo
    };
    out += &format!(
        "\nOver ±20 % in frequency the largest response varies by a factor {} for the design and {} for one TMD.\n",
        number(spread(design)),
        number(spread(&s.detuning))
    );
    out
}
