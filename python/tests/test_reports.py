"""Every kind of `report.html`, opened in a real browser (Debian's `chromium`, headless).

Each report is produced by the CLI (bench, study paper --quick, study pareto --quick,
assess, run --out, simulate --out) and loaded from `file://` with every host name
unresolvable, its network log recorded. A report passes when the browser logs no console
message, the network log holds no request to a host that Chromium does not also contact
on its own while showing an empty page (its update and account services; a page that
loads a font, a script or an image from elsewhere fails here), the DOM holds the figures and tables that report promises and no `http` at all,
and a screenshot of the page is not blank: it holds the figure palette's colours (the
Okabe–Ito blue of the first series). The bench report is also printed to PDF.

Without chromium the tests are skipped with the reason, never passed.
"""

import json
import pathlib
import re
import shutil
import subprocess

import pytest

BROWSER = shutil.which("chromium") or shutil.which("chromium-browser") or shutil.which("google-chrome")
pytestmark = pytest.mark.skipif(
    BROWSER is None, reason="chromium is not installed (apt-get install chromium): the reports were not checked in a browser"
)

FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--hide-scrollbars",
    "--host-resolver-rules=MAP * ~NOTFOUND",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--disable-default-apps",
    "--disable-extensions",
    "--disable-features=SpellCheck,Translate,OptimizationHints,MediaRouter",
    "--enable-logging=stderr",
    "--v=0",
]

# report → (CLI arguments with OUT for its folder, figures at least, tables at least,
# whether it leads with a decision)
REPORTS = {
    "bench": (["bench", "--config", "configs/bench-coco-quick.toml", "--out", "OUT"], 30, 2, False),
    "study-paper": (["study", "paper", "--quick", "--out", "OUT"], 4, 4, True),
    "study-pareto": (["study", "pareto", "--quick", "--out", "OUT"], 2, 1, True),
    "assess": (["assess", "--config", "configs/designs/paper-s1-optimum.toml", "--out", "OUT"], 3, 3, True),
    "run": (["run", "--config", "configs/cma-es-f9.toml", "--out", "OUT"], 1, 2, True),
    "simulate": (["simulate", "--out", "OUT"], 2, 0, True),
}

# Okabe–Ito blue, the first series' colour in every figure.
FIRST_SERIES = (0, 114, 178)


@pytest.fixture(scope="module")
def reports(cli, tmp_path_factory):
    root = tmp_path_factory.mktemp("reports")
    out = {}
    for name, (args, *_rest) in REPORTS.items():
        folder = root / name
        cli(*[str(folder) if a == "OUT" else a for a in args])
        out[name] = folder / "report.html"
    return out


def browse(page, tmp: pathlib.Path, *extra):
    uri = page if isinstance(page, str) else page.as_uri()
    net = tmp / f"net-{abs(hash(uri))}.json"
    p = subprocess.run(
        [BROWSER, *FLAGS, f"--log-net-log={net}", *extra, uri],
        capture_output=True,
        text=True,
        timeout=120,
    )
    return p, net


def hosts(net: pathlib.Path) -> set:
    return {u.split("/")[2] for u in re.findall(r'"url":"([^"]*)"', net.read_text()) if u.startswith("http")}


@pytest.fixture(scope="module")
def browser_own_hosts(tmp_path_factory):
    """The hosts Chromium contacts on its own (update and account services), seen while
    it shows an empty page: not the report's requests."""
    _, net = browse("about:blank", tmp_path_factory.mktemp("blank"), "--dump-dom")
    return hosts(net)


@pytest.mark.parametrize("name", list(REPORTS))
def test_the_report_opens_offline_with_its_figures(name, reports, browser_own_hosts, tmp_path):
    _, figures, tables, decision = REPORTS[name]
    page = reports[name]
    html = page.read_text()
    p, net = browse(page, tmp_path, "--dump-dom")
    assert p.returncode == 0, p.stderr[-2000:]
    console = [l for l in p.stderr.splitlines() if "CONSOLE" in l]
    assert not console, console
    outside = hosts(net) - browser_own_hosts
    assert not outside, f"requests outside the file: {outside}"
    dom = p.stdout
    assert "http" not in dom, re.findall(r".{40}http.{40}", dom)[:3]
    assert dom.count("<svg") >= figures, (dom.count("<svg"), figures)
    assert dom.count("<table") >= tables, (dom.count("<table"), tables)
    assert ("id=\"decision\"" in dom) == decision
    assert "<script" not in html and "@import" not in html and "url(" not in html
    for section in ["inputs", "checks"]:
        assert f'id="{section}"' in dom, section
    if figures:
        assert 'id="figures"' in dom
    print(f"{name}: {dom.count('<svg')} figures, {dom.count('<table')} tables, no request outside the file")


@pytest.mark.parametrize("name", list(REPORTS))
def test_a_screenshot_shows_the_figures(name, reports, tmp_path):
    Image = pytest.importorskip("PIL.Image", reason="Pillow not installed: screenshots not decoded")
    shot = tmp_path / f"{name}.png"
    p, _ = browse(reports[name], tmp_path, "--window-size=1000,8000", f"--screenshot={shot}")
    assert p.returncode == 0 and shot.exists(), p.stderr[-2000:]
    img = Image.open(shot).convert("RGB")
    colours = img.getcolors(maxcolors=1 << 24)
    assert len(colours) > 16, f"{len(colours)} colours: a blank page"
    near = sum(n for n, c in colours if all(abs(a - b) <= 12 for a, b in zip(c, FIRST_SERIES)))
    assert near > 200, f"{near} pixels of the first series' colour: no figure drawn"


def test_the_bench_report_prints_to_pdf(reports, tmp_path):
    pdf = tmp_path / "bench.pdf"
    p, _ = browse(reports["bench"], tmp_path, "--no-pdf-header-footer", f"--print-to-pdf={pdf}")
    assert p.returncode == 0 and pdf.exists(), p.stderr[-2000:]
    data = pdf.read_bytes()
    assert data.startswith(b"%PDF") and len(data) > 20_000
    assert data.count(b"/Type /Page") + data.count(b"/Type/Page") >= 2


def test_the_checks_see_a_request_and_a_console_message(browser_own_hosts, tmp_path):
    """The checks above, on a page that breaks both rules: they must see it."""
    bad = tmp_path / "bad.html"
    bad.write_text(
        '<!DOCTYPE html><html><body><img src="https://fonts.example.org/x.png">'
        '<script>console.error("boom")</script></body></html>'
    )
    p, net = browse(bad, tmp_path, "--dump-dom")
    assert any("CONSOLE" in l and "boom" in l for l in p.stderr.splitlines()), p.stderr[-2000:]
    assert "fonts.example.org" in hosts(net) - browser_own_hosts
