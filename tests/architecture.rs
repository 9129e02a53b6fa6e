//! Layering invariants of ARCHITECTURE.md, checked on the sources and the manifests:
//! - the crates depend on each other in one direction (application → problems →
//!   {framework, physics}), and the physics on numerics only;
//! - inside every crate, the modules import each other without a circle, file by file;
//! - only the application does file I/O, and its files stay small.
//!
//! The module graph is drawn from the paths a file names (`use` trees, `crate::…`,
//! `super::…`, a child module's name), not from a string search: a file depends on the
//! file that defines the longest module prefix of each path. A module may use what
//! encloses it (its ancestors' items, which Rust's scoping invites), so edges to an
//! ancestor are not counted; every other edge is, and a circle fails the test with its
//! files.

use std::collections::{BTreeMap, BTreeSet};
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

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn files(rel: &str) -> Vec<(String, String)> {
    let mut v = Vec::new();
    sources(&root().join(rel), &mut v);
    assert!(!v.is_empty(), "{rel} has sources");
    v.sort();
    v
}

/// The library crates and the application, by their source folders.
const CRATES: [&str; 4] = ["src", "algorithms/src", "problems/src", "structures/src"];

/// The `[dependencies]` of a manifest (names only).
fn dependencies(manifest: &str) -> BTreeSet<String> {
    let text = std::fs::read_to_string(root().join(manifest)).unwrap();
    let doc: toml::Table = text.parse().unwrap();
    doc.get("dependencies")
        .and_then(|d| d.as_table())
        .map(|t| t.keys().cloned().collect())
        .unwrap_or_default()
}

/// The crates depend on each other in one direction, and the physics crate on numerics
/// only: Cargo then refuses a model that imports a config schema, a catalogue or an
/// optimiser, which a source search could miss.
#[test]
fn crates_depend_in_one_direction() {
    let structures = dependencies("structures/Cargo.toml");
    let allowed: BTreeSet<String> = [
        "nalgebra",
        "rand",
        "rand_chacha",
        "rand_distr",
        "rayon",
        "serde",
        // The library of real trains is a JSON data file (real_trains.json).
        "serde_json",
        "thiserror",
    ]
    .map(String::from)
    .into();
    assert!(
        structures.is_subset(&allowed),
        "tmdopt-structures depends on {:?} beyond {allowed:?}",
        structures.difference(&allowed).collect::<Vec<_>>()
    );
    let algorithms = dependencies("algorithms/Cargo.toml");
    assert!(
        !algorithms.iter().any(|d| d.starts_with("tmdopt")),
        "the framework depends on {algorithms:?}"
    );
    let problems = dependencies("problems/Cargo.toml");
    assert!(problems.contains("tmdopt-algorithms") && problems.contains("tmdopt-structures"));
    assert!(
        !problems.contains("tmdopt"),
        "problems depend on the application"
    );
    let app = dependencies("Cargo.toml");
    assert!(app.contains("tmdopt-problems"));
}

#[test]
fn library_crates_do_no_file_io() {
    for (path, text) in files("algorithms/src")
        .into_iter()
        .chain(files("problems/src"))
        .chain(files("structures/src"))
    {
        for io in ["std::fs", "File::open", "File::create"] {
            assert!(!text.contains(io), "{path} does I/O ({io})");
        }
    }
}

/// The module path of a file inside its crate (`bridge/system/fast.rs` →
/// `bridge::system::fast`; `lib.rs`, `main.rs` → the crate root, empty).
fn module_path(rel: &str) -> Vec<String> {
    let rel = rel.trim_end_matches(".rs");
    let mut parts: Vec<String> = rel.split('/').map(String::from).collect();
    if matches!(
        parts.last().map(String::as_str),
        Some("mod" | "lib" | "main")
    ) {
        parts.pop();
    }
    parts
}

/// The text without comments (line comments, doc comments and block comments), so that
/// a doc link does not count as a dependency.
fn strip_comments(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let b = text.as_bytes();
    let (mut i, mut in_str) = (0, false);
    while i < b.len() {
        if in_str {
            if b[i] == b'\\' {
                i += 2;
                continue;
            }
            if b[i] == b'"' {
                in_str = false;
            }
            out.push(' ');
            i += 1;
        } else if b[i..].starts_with(b"r#\"") {
            // A raw string: to its `"#`.
            let end = text[i + 3..].find("\"#").map_or(b.len(), |e| i + 3 + e + 2);
            out.extend(std::iter::repeat(' ').take(end - i));
            i = end;
        } else if b[i] == b'\'' && i + 2 < b.len() && (b[i + 2] == b'\'' || b[i + 1] == b'\\') {
            // A character literal (`'"'`, `'\n'`), not a lifetime.
            let end = text[i + 2..].find('\'').map_or(b.len(), |e| i + 2 + e + 1);
            out.extend(std::iter::repeat(' ').take(end - i));
            i = end;
        } else if b[i] == b'"' {
            in_str = true;
            out.push(' ');
            i += 1;
        } else if b[i..].starts_with(b"//") {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
        } else if b[i..].starts_with(b"/*") {
            while i + 1 < b.len() && !b[i..].starts_with(b"*/") {
                i += 1;
            }
            i += 2;
        } else {
            out.push(b[i] as char);
            i += 1;
        }
    }
    out
}

/// Expands a `use` tree (`a::{b, c::{d, e}}`) into its paths.
fn expand(tree: &str) -> Vec<String> {
    let tree = tree.trim();
    let Some(open) = tree.find('{') else {
        return vec![tree.split(" as ").next().unwrap().trim().to_string()];
    };
    let prefix = &tree[..open];
    let inner = &tree[open + 1..tree.rfind('}').unwrap()];
    let (mut parts, mut depth, mut start) = (Vec::new(), 0, 0);
    for (i, ch) in inner.char_indices() {
        match ch {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                parts.push(&inner[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    parts.push(&inner[start..]);
    parts
        .into_iter()
        .filter(|p| !p.trim().is_empty())
        .flat_map(|p| expand(p).into_iter().map(move |s| format!("{prefix}{s}")))
        .collect()
}

/// Every path a file names: its `use` trees and the `a::b` paths of its code.
fn paths(code: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = code;
    while let Some(i) = rest.find("use ") {
        let boundary = i == 0
            || !rest.as_bytes()[i - 1].is_ascii_alphanumeric() && rest.as_bytes()[i - 1] != b'_';
        let after = &rest[i + 4..];
        let end = after.find(';').unwrap_or(after.len());
        if boundary {
            out.extend(expand(&after[..end]));
        }
        rest = &after[if boundary { end } else { 0 }..];
    }
    let bytes = code.as_bytes();
    let word = |c: u8| c.is_ascii_alphanumeric() || c == b'_';
    let mut i = 0;
    while i < bytes.len() {
        if word(bytes[i]) && (i == 0 || !word(bytes[i - 1]) && bytes[i - 1] != b':') {
            let mut j = i;
            while j < bytes.len()
                && (word(bytes[j])
                    || bytes[j..].starts_with(b"::") && j + 2 < bytes.len() && word(bytes[j + 2]))
            {
                j += if bytes[j] == b':' { 2 } else { 1 };
            }
            let p = &code[i..j];
            if p.contains("::") {
                out.push(p.to_string());
            }
            i = j.max(i + 1);
        } else {
            i += 1;
        }
    }
    out
}

/// The module a path of file `from` (module path `here`) lands in: the longest prefix
/// of its absolute form that is a file of the crate, or `None` outside the crate.
fn resolve(path: &str, here: &[String], modules: &BTreeSet<Vec<String>>) -> Option<Vec<String>> {
    let segs: Vec<&str> = path.split("::").map(str::trim).collect();
    let mut abs: Vec<String> = Vec::new();
    let mut it = segs.into_iter().peekable();
    // `super` of a file `a/b.rs` (module a::b) is `a`; of `a/b/mod.rs` (module a::b) is
    // `a` as well: both are the module path's parent.
    let mut base = here.to_vec();
    match *it.peek()? {
        "crate" => {
            it.next();
        }
        "super" => {
            while it.peek() == Some(&"super") {
                it.next();
                base.pop();
            }
            abs = base;
        }
        "self" => {
            it.next();
            abs = base;
        }
        first => {
            // A child module of this file (`use fast::LANES` in system.rs).
            let mut child = here.to_vec();
            child.push(first.to_string());
            if !modules.contains(&child) {
                return None;
            }
            abs = here.to_vec();
        }
    }
    abs.extend(it.map(|s| s.to_string()));
    (0..=abs.len())
        .rev()
        .map(|n| abs[..n].to_vec())
        .find(|p| modules.contains(p))
}

/// The file-level import graph of a crate: module → modules it uses (edges to its own
/// ancestors left out).
fn graph(dir: &str) -> BTreeMap<Vec<String>, BTreeSet<Vec<String>>> {
    let base = root().join(dir);
    let srcs: Vec<(Vec<String>, String)> = files(dir)
        .into_iter()
        .filter(|(p, _)| !p.contains("/tests/") && !p.ends_with("/tests.rs"))
        .map(|(p, text)| {
            let rel = Path::new(&p)
                .strip_prefix(&base)
                .unwrap()
                .display()
                .to_string();
            (module_path(&rel), strip_comments(&text))
        })
        .collect();
    let modules: BTreeSet<Vec<String>> = srcs.iter().map(|(m, _)| m.clone()).collect();
    let mut edges: BTreeMap<Vec<String>, BTreeSet<Vec<String>>> = BTreeMap::new();
    for (m, code) in &srcs {
        let entry = edges.entry(m.clone()).or_default();
        for p in paths(code) {
            if let Some(to) = resolve(&p, m, &modules) {
                if to != *m && !m.starts_with(&to) {
                    entry.insert(to);
                }
            }
        }
    }
    edges
}

fn name(m: &[String]) -> String {
    if m.is_empty() {
        "crate".into()
    } else {
        m.join("::")
    }
}

/// The circles of the graph: every strongly connected component of more than one
/// module (Tarjan's algorithm), each as its modules' names.
fn circles(edges: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>) -> Vec<Vec<String>> {
    struct Walk<'a> {
        edges: &'a BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
        index: BTreeMap<&'a Vec<String>, usize>,
        low: BTreeMap<&'a Vec<String>, usize>,
        stack: Vec<&'a Vec<String>>,
        on_stack: BTreeSet<&'a Vec<String>>,
        found: Vec<Vec<String>>,
    }
    fn visit<'a>(w: &mut Walk<'a>, m: &'a Vec<String>) {
        let i = w.index.len();
        w.index.insert(m, i);
        w.low.insert(m, i);
        w.stack.push(m);
        w.on_stack.insert(m);
        let edges = w.edges;
        for n in edges.get(m).into_iter().flatten() {
            let n = edges.get_key_value(n).map_or(n, |(k, _)| k);
            if !w.index.contains_key(n) {
                visit(w, n);
                let l = w.low[n].min(w.low[m]);
                w.low.insert(m, l);
            } else if w.on_stack.contains(n) {
                let l = w.index[n].min(w.low[m]);
                w.low.insert(m, l);
            }
        }
        if w.low[m] == w.index[m] {
            let mut component = Vec::new();
            while let Some(top) = w.stack.pop() {
                w.on_stack.remove(top);
                component.push(name(top));
                if top == m {
                    break;
                }
            }
            if component.len() > 1 {
                component.sort();
                w.found.push(component);
            }
        }
    }
    let mut w = Walk {
        edges,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on_stack: BTreeSet::new(),
        found: Vec::new(),
    };
    for m in edges.keys() {
        if !w.index.contains_key(m) {
            visit(&mut w, m);
        }
    }
    w.found
}

/// No module of any crate imports, through any chain of files, a module that imports it
/// back: each file can be read knowing only the ones below it.
#[test]
fn no_crate_has_an_import_circle() {
    let mut found = Vec::new();
    for dir in CRATES {
        for c in circles(&graph(dir)) {
            found.push(format!("{dir}: {}", c.join(", ")));
        }
    }
    if !found.is_empty() {
        for dir in CRATES {
            for (m, to) in graph(dir) {
                eprintln!(
                    "{dir}: {} -> {}",
                    name(&m),
                    to.iter().map(|t| name(t)).collect::<Vec<_>>().join(", ")
                );
            }
        }
    }
    assert!(
        found.is_empty(),
        "import circles among:\n{}",
        found.join("\n")
    );
}

/// The graph sees real edges (so the test above cannot pass on an empty graph), and a
/// circle put in on purpose is found.
#[test]
fn the_module_graph_sees_edges_and_circles() {
    let app = graph("src");
    let key = |s: &str| s.split("::").map(String::from).collect::<Vec<_>>();
    assert!(
        app[&key("config")].contains(&key("registry")),
        "{:?}",
        app[&key("config")]
    );
    assert!(app[&key("bench::runner")].contains(&key("bench::config")));
    let structures = graph("structures/src");
    assert!(structures[&key("bridge::system::fast::lanes")]
        .contains(&key("bridge::system::fast::lanes::arith")));
    assert!(structures[&key("bridge::timestep")].contains(&key("bridge::system")));
    let mut broken = structures.clone();
    broken
        .get_mut(&key("bridge::beam"))
        .unwrap()
        .insert(key("bridge::timestep"));
    let c = circles(&broken);
    assert!(
        c.iter().any(|c| c.contains(&"bridge::beam".to_string())),
        "a circle put in on purpose: {c:?}"
    );
    assert_eq!(
        expand("a::{b, c::{d, e as f}}"),
        ["a::b", "a::c::d", "a::c::e"]
    );
    assert_eq!(
        strip_comments("x // crate::y\n\"crate::z\" w"),
        format!("x \n{}w", " ".repeat(11))
    );
}

/// Library files stay about 600 lines or below (700 at most), one concept each; the
/// exceptions say why.
#[test]
fn library_files_stay_small() {
    let exceptions = [
        // The 24 BBOB functions side by side, as COCO's own source has them: each is a
        // few lines, and reading them together is how they are checked against COCO.
        ("problems/src/bbob/functions.rs", 900),
        // The building's schema with its hand-written excitation table; to become a
        // tagged enum with its own module (issue 30, what is left).
        ("problems/src/building/config.rs", 800),
    ];
    for dir in ["algorithms/src", "problems/src", "structures/src"] {
        for (path, text) in files(dir) {
            if path.contains("/tests/") || path.ends_with("/tests.rs") {
                continue;
            }
            let n = text.lines().count();
            let limit = exceptions
                .iter()
                .find(|(p, _)| path.ends_with(p))
                .map_or(700, |&(_, l)| l);
            assert!(
                n <= limit,
                "{path} has {n} lines (limit {limit}); split it by concept"
            );
        }
    }
}

/// Files of `src/` stay small enough to read in one sitting (about 400 lines).
#[test]
fn application_files_stay_small() {
    for (path, text) in files("src") {
        let n = text.lines().count();
        assert!(n <= 420, "{path} has {n} lines; split it by job");
    }
}
