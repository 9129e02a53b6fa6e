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
