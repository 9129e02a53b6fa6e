//! Layering invariants of ARCHITECTURE.md, checked on the sources: the bridge model knows
//! nothing about optimisation, the framework knows no concrete problem, and only the
//! application does file I/O.

use std::path::Path;

fn sources(dir: &Path, out: &mut Vec<(String, String)>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            sources(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push((
                p.display().to_string(),
                std::fs::read_to_string(&p).unwrap(),
            ));
        }
    }
}

fn files(rel: &str) -> Vec<(String, String)> {
    let mut v = Vec::new();
    sources(&Path::new(env!("CARGO_MANIFEST_DIR")).join(rel), &mut v);
    assert!(!v.is_empty(), "{rel} has sources");
    v
}

#[test]
fn bridge_model_knows_nothing_about_optimisation() {
    for (path, text) in files("problems/src/bridge/model") {
        assert!(
            !text.contains("tmdopt_algorithms"),
            "{path} uses the framework"
        );
    }
}

#[test]
fn framework_knows_no_concrete_problem() {
    for (path, text) in files("algorithms/src") {
        assert!(
            !text.contains("tmdopt_problems"),
            "{path} uses a problem crate"
        );
    }
}

#[test]
fn library_crates_do_no_file_io() {
    for (path, text) in files("algorithms/src")
        .into_iter()
        .chain(files("problems/src"))
    {
        for io in ["std::fs", "File::open", "File::create"] {
            assert!(!text.contains(io), "{path} does I/O ({io})");
        }
    }
}

/// The top-level module of `src/` that a file belongs to (`src/bench/runner.rs` → `bench`).
fn module_of(path: &str) -> String {
    let rel = path.split("/src/").last().unwrap();
    rel.split('/')
        .next()
        .unwrap()
        .trim_end_matches(".rs")
        .to_string()
}

/// No import cycle among the application's modules (`use crate::a` in module b is an edge
/// b → a): each module can be read knowing only the ones below it.
#[test]
fn application_modules_have_no_import_cycle() {
    use std::collections::{BTreeMap, BTreeSet};
    let mut edges: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let src = files("src");
    let modules: BTreeSet<String> = src.iter().map(|(p, _)| module_of(p)).collect();
    for (path, text) in &src {
        let from = module_of(path);
        for m in &modules {
            if *m != from
                && (text.contains(&format!("crate::{m}::"))
                    || text.contains(&format!("crate::{m};"))
                    || text.contains(&format!("crate::{m}::{{")))
            {
                edges.entry(from.clone()).or_default().insert(m.clone());
            }
        }
    }
    // Depth-first search for a back edge.
    fn visit(
        m: &str,
        edges: &BTreeMap<String, BTreeSet<String>>,
        stack: &mut Vec<String>,
        done: &mut BTreeSet<String>,
    ) {
        if done.contains(m) {
            return;
        }
        if let Some(i) = stack.iter().position(|s| s == m) {
            panic!("import cycle: {} -> {m}", stack[i..].join(" -> "));
        }
        stack.push(m.to_string());
        for n in edges.get(m).into_iter().flatten() {
            visit(n, edges, stack, done);
        }
        stack.pop();
        done.insert(m.to_string());
    }
    let mut done = BTreeSet::new();
    for m in &modules {
        visit(m, &edges, &mut Vec::new(), &mut done);
    }
    assert!(
        edges.get("config").is_some_and(|e| e.contains("registry")),
        "the test sees edges"
    );
}

/// Files of `src/` stay small enough to read in one sitting (about 400 lines).
#[test]
fn application_files_stay_small() {
    for (path, text) in files("src") {
        let n = text.lines().count();
        assert!(n <= 420, "{path} has {n} lines; split it by job");
    }
}
