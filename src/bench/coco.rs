//! The bench's COCO experiment data: `OUT/coco/{optimiser label}/`, one algorithm folder
//! per optimiser, rewritten from the records' COCO data (so a resumed or merged bench
//! writes what an uninterrupted one does). The format is [`crate::coco`]'s.

use std::path::Path;

use super::config::BenchPlan;
use super::ioh::{algorithm_info, fresh_dir};
use super::runner::RunRecord;
use crate::coco::CocoExperiment;

/// Folder of the data under the bench's output folder.
pub(crate) const COCO_DIR: &str = "coco";

pub(crate) fn write_experiments(
    out: &Path,
    plan: &BenchPlan,
    records: &[RunRecord],
) -> anyhow::Result<()> {
    let root = fresh_dir(out, COCO_DIR)?;
    for o in &plan.optimizers {
        let info = algorithm_info(plan, o)?;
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
