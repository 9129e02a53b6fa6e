//! The bench's COCO experiment data: `OUT/coco/{optimiser label}/`, one algorithm folder
//! per optimiser, rewritten from the records' COCO data (so a resumed or merged bench
//! writes what an uninterrupted one does). The format is [`crate::coco`]'s.

use std::path::Path;

use super::config::BenchPlan;
use super::runner::RunRecord;
use crate::coco::CocoExperiment;
use crate::output::path_error;

/// Folder of the data under the bench's output folder.
pub(crate) const COCO_DIR: &str = "coco";

pub(crate) fn write_experiments(
    out: &Path,
    plan: &BenchPlan,
    records: &[RunRecord],
) -> anyhow::Result<()> {
    let root = out.join(COCO_DIR);
    if root.exists() {
        std::fs::remove_dir_all(&root).map_err(|e| path_error("cannot remove", &root, &e))?;
    }
    for o in &plan.optimizers {
        let info = format!(
            "tmdopt {} {} {}; master seed {}",
            crate::VERSION,
            o.name,
            serde_json::to_string(&o.params)?,
            plan.raw.master_seed
        );
        let mut exp = CocoExperiment::new(&o.label, &info);
        exp.runs = records
            .iter()
            .filter(|r| r.label == o.label)
            .filter_map(|r| r.coco.clone())
            .collect();
        if exp.runs.is_empty() {
            continue;
        }
        exp.write(&root.join(crate::ioh::file_safe(&o.label)))?;
    }
    Ok(())
}
