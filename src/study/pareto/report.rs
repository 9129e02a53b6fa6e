//! The report and figures of `tmdopt study pareto`.

use std::path::Path;

use super::ParetoResults;
use crate::front::scatter;
use crate::output::markdown_table;

/// One scatter set per scenario of `value` against the TMD mass.
fn by_scenario(
    r: &ParetoResults,
    value: impl Fn(&super::ReportedPoint) -> f64,
) -> Vec<(&'static str, Vec<(f64, f64)>)> {
    let labels = ["scenario 1", "scenario 2", "scenario 3"];
    r.scenarios
        .iter()
        .zip(labels)
        .map(|(s, l)| {
            (
                l,
                s.front.iter().map(|q| (q.tmd_mass_kg, value(q))).collect(),
            )
        })
        .collect()
}

pub(super) fn figures(out: &Path, r: &ParetoResults) -> std::io::Result<()> {
    let mut sets = by_scenario(r, |q| q.mean_dynamic_max_mm);
    sets.push((
        "paper 3% design",
        vec![(r.paper_design[0], r.paper_design[1])],
    ));
    scatter(
        &out.join("front_mass_dmax.svg"),
        "TMD mass vs mean d_max (robust sample)",
        ("total TMD mass (kg)", "mean d_max (mm)"),
        &sets,
    )?;
    scatter(
        &out.join("front_mass_stroke.svg"),
        "TMD mass vs largest stroke over the sample",
        ("total TMD mass (kg)", "max stroke (mm)"),
        &by_scenario(r, |q| q.max_stroke_mm),
    )
}

pub(super) fn report(r: &ParetoResults, wall: f64) -> String {
    let n = crate::text::number;
    let mut s = String::from("# Pareto study: TMD mass vs robust d_max vs stroke\n\n");
    if r.quick {
        s += "**Quick run** (`--quick`): tiny sample and budget; the numbers show the format only.\n\n";
    }
    s += &format!(
        "Paper bridge (docs/MODEL.md), random bridge, truck, speed and class-C road of `configs/paper-robust.toml`: \
         {} members for the optimisation, {} fresh members for validation. NSGA-II, population {}, {} generations, seed {}; \
         total TMD mass 0.5–10% of the bridge's mass, shared equally by the TMDs of a layout. Wall time {:.1} s.\n\n",
        r.sizes.samples, r.sizes.validation_samples, r.sizes.population, r.sizes.generations, r.seed, wall
    );
    let rows: Vec<Vec<String>> = r
        .scenarios
        .iter()
        .map(|sc| {
            let knee = sc.knee.as_ref().map_or("—".into(), |k| {
                format!(
                    "{} kg: {} mm, stroke {} mm",
                    n(k.tmd_mass_kg),
                    n(k.mean_dynamic_max_mm),
                    n(k.max_stroke_mm)
                )
            });
            let lightest = sc.front.first().map_or("—".into(), |q| {
                format!("{} kg: {} mm", n(q.tmd_mass_kg), n(q.mean_dynamic_max_mm))
            });
            let heaviest = sc.front.last().map_or("—".into(), |q| {
                format!("{} kg: {} mm", n(q.tmd_mass_kg), n(q.mean_dynamic_max_mm))
            });
            // The lowest share reached, so that "none" says how far off the limit is.
            let lowest = sc
                .validation
                .iter()
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .map_or(String::new(), |(m, p)| {
                    format!(" (lowest {:.0}% at {} kg)", 100.0 * p, n(*m))
                });
            let reliable = sc.smallest_reliable_mass_kg.map_or(
                format!("none of {} checked designs{lowest}", sc.validation.len()),
                |m| format!("{} kg", n(m)),
            );
            vec![
                sc.scenario.to_string(),
                sc.front.len().to_string(),
                lightest,
                heaviest,
                knee,
                reliable,
            ]
        })
        .collect();
    s += &markdown_table(
        &[
            "scenario",
            "designs",
            "lightest",
            "heaviest",
            "knee",
            &format!("smallest mass with P(DAF > {:.3}) ≤ 5%", r.daf_limit),
        ],
        &rows,
    );
    let [m, d, st] = r.paper_design;
    s += &format!(
        "\nThe paper's scenario-1 design (3%: {} kg, k = 2.014e7 N/m, c = 5.02e3 N·s/m) on the same sample: mean d_max {} mm, stroke {} mm. ",
        n(m), n(d), n(st)
    );
    s += &match &r.lighter_equal_design {
        Some(q) if q.tmd_mass_kg < m => format!(
            "The scenario-1 front reaches the same mean d_max with {} kg ({:.0}% of its mass).\n",
            n(q.tmd_mass_kg),
            100.0 * q.tmd_mass_kg / m
        ),
        Some(q) => format!(
            "The lightest front design as good needs {} kg: the paper design is on or near the front.\n",
            n(q.tmd_mass_kg)
        ),
        None => "No design of the front is as good: the paper design is beyond the front's range.\n".into(),
    };
    s += "\nFigures: `front_mass_dmax.svg`, `front_mass_stroke.svg`; every design with its k and c in `pareto.json`.\n";
    s
}
