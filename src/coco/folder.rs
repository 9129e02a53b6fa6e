//! An algorithm's COCO folder: its runs, in order, written as one COCO observer session.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::{c_exp, CocoRunData, COCO_VERSION, INDEX_FILE};
use crate::output::{path_error, write_atomic};

/// An algorithm's COCO folder: its name, info line and runs, in the order they were
/// added (`tmdopt-coco.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CocoExperiment {
    /// tmdopt's version that wrote the folder.
    pub tmdopt_version: String,
    /// COCO's `algId` (no spaces: cocopp's legends).
    pub algorithm: String,
    /// The `.info` files' comment line.
    pub info: String,
    /// The runs.
    pub runs: Vec<CocoRunData>,
}

fn header(fopt: f64) -> String {
    format!(
        "% f evaluations | g evaluations | best noise-free fitness - Fopt ({}) + sum g_i+ | measured fitness | best measured fitness or single-digit g-values | x1 | x2...\n",
        c_exp(fopt, 12, false)
    )
}

impl CocoExperiment {
    /// An empty experiment.
    pub fn new(algorithm: &str, info: &str) -> Self {
        Self {
            tmdopt_version: crate::VERSION.into(),
            algorithm: algorithm
                .chars()
                .map(|c| if c == ' ' { '_' } else { c })
                .collect(),
            info: info.into(),
            runs: Vec::new(),
        }
    }

    /// The folder's files (relative path → content), as one COCO observer session that
    /// saw the runs in order writes them.
    pub fn files(&self) -> BTreeMap<String, String> {
        let mut files: BTreeMap<String, String> = BTreeMap::new();
        let mut last: Option<(u32, usize)> = None;
        let mut rel = String::new();
        for run in &self.runs {
            let f = run.function;
            let info_name = format!("bbobexp_f{f}.info");
            let new_line = last != Some((f, run.dim));
            if new_line {
                let stem = format!("data_f{f}/bbobexp_f{f}_DIM{}", run.dim);
                rel = stem.clone();
                let mut k = 0;
                while files.contains_key(&format!("{rel}.dat")) {
                    k += 1;
                    rel = format!("{stem}-{k:04}");
                }
                last = Some((f, run.dim));
                let exists = files.contains_key(&info_name);
                let info = files.entry(info_name.clone()).or_default();
                if exists {
                    info.push('\n');
                }
                let _ = write!(
                    info,
                    "suite = '{}', funcId = {f}, DIM = {}, Precision = {}, algId = '{}', coco_version = '{COCO_VERSION}', logger = 'bbob', data_format = 'bbob-new2', settings = ''\n% {}\n{rel}.dat",
                    run.suite,
                    run.dim,
                    c_exp(1e-8, 3, false),
                    self.algorithm,
                    self.info
                );
            }
            let info = files.entry(info_name).or_default();
            let _ = write!(
                info,
                ", {}:{}|{}",
                run.instance,
                run.evaluations,
                c_exp(run.best_gap, 1, false)
            );
            let h = header(run.fopt);
            for (ext, body) in [
                ("dat", run.dat.as_str()),
                ("tdat", run.tdat.as_str()),
                ("rdat", ""),
                ("mdat", ""),
            ] {
                let s = files.entry(format!("{rel}.{ext}")).or_default();
                s.push_str(&h);
                s.push_str(body);
            }
        }
        files
    }

    /// Writes the folder `dir` (created if needed): every file atomically, the index last.
    pub fn write(&self, dir: &Path) -> std::io::Result<()> {
        for (rel, text) in self.files() {
            let path = dir.join(&rel);
            if let Some(parent) = path.parent() {
                std::fs::create_dir_all(parent)
                    .map_err(|e| path_error("cannot create", parent, &e))?;
            }
            write_atomic(&path, text.as_bytes())?;
        }
        let index = serde_json::to_string(self).map_err(std::io::Error::other)?;
        write_atomic(&dir.join(INDEX_FILE), index.as_bytes())
    }

    /// Appends `runs` to the experiment of the folder `dir` (a new one when the folder
    /// holds none) and rewrites it. A folder of another algorithm is refused: COCO keeps
    /// one folder per algorithm.
    pub fn append(dir: &Path, fresh: CocoExperiment) -> anyhow::Result<()> {
        let path = dir.join(INDEX_FILE);
        let mut exp = match std::fs::read_to_string(&path) {
            Ok(text) => {
                let old: CocoExperiment = serde_json::from_str(&text).map_err(|e| {
                    anyhow::anyhow!("{}: not a tmdopt COCO index: {e}", path.display())
                })?;
                if old.algorithm != fresh.algorithm || old.info != fresh.info {
                    return Err(crate::error::InputError::new(format!(
                        "--coco: {} holds the runs of {} ({}); COCO keeps one folder per algorithm: use another folder",
                        dir.display(),
                        old.algorithm,
                        old.info
                    ))
                    .into());
                }
                old
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => CocoExperiment {
                runs: Vec::new(),
                ..fresh.clone()
            },
            Err(e) => return Err(path_error("cannot read", &path, &e).into()),
        };
        exp.runs.extend(fresh.runs);
        exp.write(dir)?;
        Ok(())
    }
}
