"""report.html: rendered for two scenarios, opened in headless Chromium, no broken links."""

from __future__ import annotations

import json
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import urlparse

import pytest
from browser import Browser, chromium

from hopsim.cli import main
from hopsim.html_report import write_report
from hopsim.runs.summary import rows_of

# a short simulation (figures and animation) and a gait search (one folder per gait)
RUNS = {
    "slip-stable": ["--set", "t_end=2"],
    "slip-unstable-gait": ["--no-animation"],
}

CHECKS = """({
  images: Array.from(document.images).map(i => [i.getAttribute('src'),
                                                 i.complete && i.naturalWidth > 0]),
  quantities: Array.from(document.querySelectorAll('table.comparison tbody tr'))
                   .map(tr => tr.cells[0].textContent.trim()),
})"""


@pytest.fixture(scope="module")
def folders(tmp_path_factory) -> dict[str, Path]:
    root = tmp_path_factory.mktemp("html")
    for name, extra in RUNS.items():
        assert main(["run", name, "--out", str(root / name), *extra]) == 0
    return {name: root / name for name in RUNS}


class _Links(HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.targets: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        self.targets += [v for k, v in attrs if k in ("href", "src") and v]


def links(page: Path) -> list[str]:
    parser = _Links()
    parser.feed(page.read_text())
    return parser.targets


@pytest.mark.parametrize("name", sorted(RUNS))
def test_no_broken_links(folders, name):
    folder = folders[name]
    targets = links(folder / "report.html")
    assert targets
    for t in targets:
        assert not urlparse(t).scheme, f"{t}: the report links only its own files"
        assert (folder / t).exists(), f"broken link {t}"
    summary = json.loads((folder / "summary.json").read_text())
    assert "report.html" in summary["files"]
    listed = {f for f in summary["files"] if f != "report.html"}
    assert listed <= set(targets), "every file of the report is linked or shown"


@pytest.mark.parametrize("name", sorted(RUNS))
def test_page_in_chromium(folders, name, tmp_path):
    if chromium() is None:
        pytest.skip("chromium is not installed (apt-get install chromium; .ci/run installs it)")
    folder = folders[name]
    with Browser() as browser:
        page = browser.load(folder / "report.html", CHECKS)
    shot = tmp_path / f"{name}.png"
    shot.write_bytes(page.screenshot)
    assert page.screenshot.startswith(b"\x89PNG") and shot.stat().st_size > 10_000
    assert page.errors == []
    summary = json.loads((folder / "summary.json").read_text())
    images = page.value["images"]
    assert len(images) == sum(f.endswith((".png", ".gif")) for f in summary["files"])
    assert all(ok for _, ok in images), [src for src, ok in images if not ok]
    assert page.value["quantities"] == [r["quantity"] for r in rows_of(summary)]


def row(quantity: str, verdict: str, reason: str = "") -> dict:
    return {
        "quantity": quantity,
        "claim": "value",
        "thesis": 2.0,
        "thesis_kind": "printed",
        "tolerance": "rel 0.01",
        "ours": 2.5,
        "abs_diff": 0.5,
        "rel_diff": 0.25,
        "verdict": verdict,
        "reason": reason,
        "note": "",
    }


def test_comparison_page_links_its_variants(tmp_path):
    """A comparison's page shows its variants' rows and links their pages."""
    (tmp_path / "a").mkdir()
    (tmp_path / "a" / "summary.json").write_text("{}")
    (tmp_path / "a" / "report.html").write_text("<!DOCTYPE html>")
    summary = {
        "scenario": "not-a-packaged-scenario",
        "title": "two <variants>",
        "source": "S §0",
        "kind": "comparison",
        "variants": [
            {
                "label": "a",
                "outcome": {"reason": "completed"},
                "steps": 3,
                "comparison": [row("x of a", "differs, explained", "erratum: 2 is 2.5")],
            }
        ],
        "comparison": [row("a minus b", "differs")],
        "verdicts": {"reproduces": 0, "differs, explained": 1, "differs": 1},
        "files": ["summary.json", "a/summary.json", "report.html"],
    }
    (tmp_path / "summary.json").write_text(json.dumps(summary))
    html = write_report(tmp_path).read_text()
    assert "two &lt;variants&gt;" in html
    assert "erratum: 2 is 2.5" in html and "25 %" in html
    assert set(links(tmp_path / "report.html")) == {
        "summary.json",
        "a/summary.json",
        "a/report.html",
    }
