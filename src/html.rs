//! `report.html`: one self-contained page per result (bench, study, assess, run,
//! simulate), written beside the Markdown and figures a command writes today.
//!
//! The page holds everything: CSS inline, figures as inline SVG (read from the figure
//! files of the same folder), no script, no font, image or style from anywhere else, so
//! it opens from `file://` with no network and can be mailed as one file. The layout
//! reads on a phone (tables scroll sideways, figures scale to the width) and prints (a
//! print stylesheet: no link colours, figures not split across pages; `chromium
//! --headless --print-to-pdf report.html`). The order is a report's: the decision first
//! (what to build, whether it meets the limit, with what probability), then the
//! details, the figures, the inputs (config, seed, version), and how the numbers were
//! checked. Markdown bodies are rendered with `pulldown-cmark` (CommonMark and tables).

use std::fmt::Write as _;
use std::path::Path;

use crate::output::write_atomic;

/// What a report says, in the order it says it.
#[derive(Debug, Clone, Default)]
pub struct Report {
    /// The page title (also the first heading).
    pub title: String,
    /// One line under the title: version, seed, wall time.
    pub subtitle: String,
    /// The decision, shown first and boxed (Markdown); `None` for a benchmark.
    pub decision: Option<String>,
    /// The details (Markdown).
    pub body: String,
    /// Figures: an SVG file of the report's folder and its caption.
    pub figures: Vec<(String, String)>,
    /// The inputs: a heading and a preformatted text (the config, the command).
    pub inputs: Vec<(String, String)>,
    /// How the numbers were checked (Markdown).
    pub checks: String,
}

/// How every report says where its numbers were checked.
pub const CHECKS: &str = "The models and optimisers are checked against independent sources — closed forms, published tables, COCO's `cocoex`, pycma, pymoo, a numpy model, VBI-2D and OpenSees — in the test suite; `docs/VALIDATION.md` of the repository lists each check, its tolerance and how it was shown to fail when the model is broken.";

const CSS: &str = r#"
:root { --ink: #1b1b1b; --muted: #555; --rule: #d0d0d0; --accent: #0072b2; --ok: #00734d; --bad: #b03a00; }
* { box-sizing: border-box; }
body { font-family: system-ui, -apple-system, "Segoe UI", Roboto, "Helvetica Neue", Arial, sans-serif;
       color: var(--ink); background: #fff; margin: 0 auto; padding: 1rem; max-width: 72rem; line-height: 1.45; }
h1 { font-size: 1.6rem; margin: 0.2rem 0; }
h2 { font-size: 1.25rem; margin-top: 2rem; border-bottom: 1px solid var(--rule); padding-bottom: 0.2rem; }
h3 { font-size: 1.05rem; }
.subtitle { color: var(--muted); margin: 0 0 1rem 0; }
.decision { border: 2px solid var(--accent); border-radius: 6px; padding: 0.6rem 1rem; background: #f3f8fc; }
.decision h2:first-child, .decision h1:first-child { margin-top: 0.3rem; border: none; }
.table { overflow-x: auto; margin: 0.6rem 0; }
table { border-collapse: collapse; font-size: 0.88rem; }
th, td { border: 1px solid var(--rule); padding: 0.25rem 0.45rem; text-align: right; white-space: nowrap; }
th { background: #f2f2f2; }
td:first-child, th:first-child { text-align: left; }
figure { margin: 1.2rem 0; }
.fig svg { width: 100%; height: auto; display: block; }
figcaption { color: var(--muted); font-size: 0.9rem; margin-top: 0.3rem; }
pre { background: #f6f6f6; border: 1px solid var(--rule); padding: 0.6rem; overflow-x: auto; font-size: 0.8rem; }
code { font-size: 0.9em; }
blockquote { margin: 0.5rem 0; padding: 0.3rem 0.8rem; border-left: 4px solid #e69f00; background: #fffaf0; }
footer { color: var(--muted); font-size: 0.8rem; margin-top: 2rem; border-top: 1px solid var(--rule); padding-top: 0.5rem; }
@media (max-width: 40rem) { body { padding: 0.5rem; } h1 { font-size: 1.3rem; } table { font-size: 0.78rem; } }
@media print {
  body { max-width: none; padding: 0; font-size: 10pt; }
  a { color: inherit; text-decoration: none; }
  figure, .decision, tr { break-inside: avoid; }
  h2 { break-after: avoid; }
  .table { overflow: visible; }
  pre { white-space: pre-wrap; }
}
"#;

fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            _ => out.push(c),
        }
    }
    out
}

/// Markdown (CommonMark with tables) as HTML; every table in a sideways-scrolling box.
pub fn markdown(md: &str) -> String {
    use pulldown_cmark::{html, Options, Parser};
    let mut out = String::new();
    html::push_html(
        &mut out,
        Parser::new_ext(md, Options::ENABLE_TABLES | Options::ENABLE_STRIKETHROUGH),
    );
    out.replace("<table>", "<div class=\"table\"><table>")
        .replace("</table>", "</table></div>")
}

/// A figure file's SVG for inlining: no XML prologue, no namespace attribute (inline
/// SVG in HTML needs none), labelled for screen readers.
fn inline_svg(svg: &str, caption: &str) -> String {
    let start = svg.find("<svg").unwrap_or(0);
    svg[start..]
        .replacen(" xmlns=\"http://www.w3.org/2000/svg\"", "", 1)
        .replacen(
            "<svg ",
            &format!("<svg role=\"img\" aria-label=\"{}\" ", escape(caption)),
            1,
        )
}

/// The page.
pub fn page(dir: &Path, r: &Report) -> String {
    let mut s = String::new();
    let _ = write!(
        s,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<meta name=\"generator\" content=\"tmdopt {}\">\n<title>{}</title>\n<style>{CSS}</style>\n</head>\n<body>\n<header><h1>{}</h1><p class=\"subtitle\">{}</p></header>\n",
        crate::VERSION,
        escape(&r.title),
        escape(&r.title),
        escape(&r.subtitle)
    );
    if let Some(d) = &r.decision {
        let _ = write!(
            s,
            "<section class=\"decision\" id=\"decision\">\n{}</section>\n",
            markdown(d)
        );
    }
    let _ = write!(s, "<main>\n{}", markdown(&r.body));
    if !r.figures.is_empty() {
        s.push_str("<h2 id=\"figures\">Figures</h2>\n");
        for (file, caption) in &r.figures {
            match std::fs::read_to_string(dir.join(file)) {
                Ok(svg) => {
                    let _ = writeln!(
                        s,
                        "<figure><div class=\"fig\">{}</div><figcaption>{} (<code>{}</code>)</figcaption></figure>",
                        inline_svg(&svg, caption),
                        escape(caption),
                        escape(file)
                    );
                }
                Err(_) => {
                    let _ = writeln!(
                        s,
                        "<p>Figure <code>{}</code> was not written.</p>",
                        escape(file)
                    );
                }
            }
        }
    }
    if !r.inputs.is_empty() {
        s.push_str("<h2 id=\"inputs\">Inputs</h2>\n");
        for (what, text) in &r.inputs {
            let _ = write!(
                s,
                "<h3>{}</h3>\n<pre>{}</pre>\n",
                escape(what),
                escape(text)
            );
        }
    }
    if !r.checks.is_empty() {
        let _ = write!(
            s,
            "<h2 id=\"checks\">How the numbers were checked</h2>\n{}",
            markdown(&r.checks)
        );
    }
    let _ = write!(
        s,
        "</main>\n<footer>Written by tmdopt {}. This page is self-contained: it loads nothing from elsewhere.</footer>\n</body>\n</html>\n",
        crate::VERSION
    );
    s
}

/// Writes `dir/report.html` atomically.
pub fn write(dir: &Path, r: &Report) -> std::io::Result<()> {
    write_atomic(&dir.join("report.html"), page(dir, r).as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A page with a table, a figure and an input: the figure inlined without its
    /// namespace URL, the table scrollable, nothing that loads from elsewhere.
    #[test]
    fn a_page_is_self_contained() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(
            dir.path().join("f.svg"),
            "<svg width=\"9\" height=\"5\" viewBox=\"0 0 9 5\" xmlns=\"http://www.w3.org/2000/svg\"><rect/></svg>",
        )
        .unwrap();
        let r = Report {
            title: "t <1>".into(),
            subtitle: "s".into(),
            decision: Some("**Build it.**".into()),
            body: "| a | b |\n|---|---|\n| 1 | 2 |\n".into(),
            figures: vec![
                ("f.svg".into(), "cap".into()),
                ("missing.svg".into(), "m".into()),
            ],
            inputs: vec![("config".into(), "x = \"<y>\"".into())],
            checks: CHECKS.into(),
        };
        let html = page(dir.path(), &r);
        assert!(html.contains("<title>t &lt;1&gt;</title>"));
        assert!(html.contains("<div class=\"table\"><table>"));
        assert!(html.contains("<svg role=\"img\" aria-label=\"cap\" width=\"9\""));
        assert!(html.contains("<strong>Build it.</strong>"));
        assert!(html.contains("x = &quot;&lt;y&gt;&quot;"));
        assert!(html.contains("Figure <code>missing.svg</code> was not written"));
        assert!(!html.contains("http"), "{html}");
        assert!(html.find("decision") < html.find("<table>"));
    }
}
