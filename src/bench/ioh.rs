//! The bench's IOHprofiler logs: `OUT/ioh/{optimiser label}/`, one algorithm folder per
//! optimiser, regenerated from the records (so a resumed bench logs like an
//! uninterrupted one). The layout is [`crate::ioh`]'s.

use std::path::Path;

use super::config::BenchPlan;
use super::runner::RunRecord;
use crate::ioh::{instance_of, IohFunction, IohLog, IohRun};
use crate::output::path_error;

/// Folder of the logs under the bench's output folder.
pub(crate) const IOH_DIR: &str = "ioh";

pub(crate) fn write_logs(
    out: &Path,
    plan: &BenchPlan,
    records: &[RunRecord],
) -> anyhow::Result<()> {
    let root = fresh_dir(out, IOH_DIR)?;
    for o in &plan.optimizers {
        let info = algorithm_info(plan, o)?;
        let mut log = IohLog::new(&o.label, &info);
        for (pi, (p, problem)) in plan.problems.iter().enumerate() {
            let function = IohFunction::of_bench_problem(&p.name, &p.label, pi);
            for r in records
                .iter()
                .filter(|r| r.problem == p.label && r.label == o.label)
            {
                let (instance, optimum) = match r.instance {
                    Some(i) => (i, r.known_optimum),
                    None => (instance_of(&p.params), problem.known_optimum()),
                };
                let types = problem.variable_types();
                if let Some(run) = IohRun::from_result(&r.result, &types, optimum, instance) {
                    log.add(&function, problem.dim(), run);
                }
            }
        }
        let dir = root.join(crate::ioh::file_safe(&o.label));
        std::fs::create_dir_all(&dir).map_err(|e| path_error("cannot create", &dir, &e))?;
        log.write(&dir)?;
    }
    Ok(())
}

/// `out/name`, emptied: the logs are regenerated whole from the records.
pub(crate) fn fresh_dir(out: &Path, name: &str) -> std::io::Result<std::path::PathBuf> {
    let root = out.join(name);
    if root.exists() {
        std::fs::remove_dir_all(&root).map_err(|e| path_error("cannot remove", &root, &e))?;
    }
    Ok(root)
}

/// An optimiser's description in the bench's logs (IOH's `info`, COCO's comment line):
/// tmdopt's version, the optimiser, its parameters and the master seed.
pub(crate) fn algorithm_info(
    plan: &BenchPlan,
    o: &super::config::Entry,
) -> serde_json::Result<String> {
    Ok(format!(
        "tmdopt {} {} {}; master seed {}",
        crate::VERSION,
        o.name,
        serde_json::to_string(&o.params)?,
        plan.raw.master_seed
    ))
}
