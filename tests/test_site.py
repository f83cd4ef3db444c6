"""The reading site (`make site`, scripts/site.py) in a real browser: Debian's headless Chromium,
driven by playwright through its executable path, with every request outside the local server
blocked. Every page loads with no console error and no failed request, every image loads, every
internal link and anchor resolves (each result id's anchor included), the mathematics is typeset
by MathJax (no TeX source left on a page), navigation reaches every page and search finds a figure
by its name. Screenshots of the landing page, a figure page and the comparison go to
_site/screenshots/.

Skipped, with one line saying how to get it, where /usr/bin/chromium is missing.
"""

import csv
import functools
import http.server
import re
import subprocess
import tempfile
import threading
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urljoin, urlsplit

import pytest

CHROMIUM = Path("/usr/bin/chromium")
if not CHROMIUM.exists():
    pytest.skip("site test needs Chromium: apt-get install -y chromium (Debian's package)",
                allow_module_level=True)

from playwright.sync_api import sync_playwright  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
BUILD = ROOT / "_site"
SITE = BUILD / "html"
SCREENSHOTS = BUILD / "screenshots"
FLAGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"]
# a figure page of the paper; words of a figure's name as a reader would type them, and the
# page search must list first (Fig. 17: "roll error surface of the Gyro MEMS, acceleration
# sensitivity only"); a result id
FIGURE_PAGE = "fig11"
FIGURE_QUERY, FIGURE_FOUND = "MEMS acceleration sensitivity surface", "fig17"
RESULT_ID = "fig08.mems.scale"

# What a page shows after load, read in the page: every link, every id, every image, the math.
PAGE_STATE = """() => {
  const main = document.querySelector('main') || document.body;
  const shown = main.cloneNode(true);
  shown.querySelectorAll('pre, code, script, style, mjx-container, .highlight, textarea')
       .forEach(e => e.remove());
  return {
    links: [...document.querySelectorAll('a[href]')].map(a => a.getAttribute('href')),
    ids: [...document.querySelectorAll('[id]')].map(e => e.id),
    images: [...document.images].map(i => ({src: i.currentSrc || i.src,
                                             ok: i.complete && i.naturalWidth > 0})),
    math: document.querySelectorAll('.math').length,
    math_unrendered: [...document.querySelectorAll('.math')]
                       .filter(e => !e.querySelector('mjx-container'))
                       .map(e => e.textContent.slice(0, 80)),
    math_errors: document.querySelectorAll('mjx-merror').length,
    text: shown.innerText,
  };
}"""
# TeX source a reader should never see: display or inline delimiters, or $...\command...$
RAW_TEX = re.compile(r"\$\$|\\\(|\\\)|\\\[|\\\]|\\begin\{|\$[^$\n]*\\[A-Za-z]+[^$\n]*\$")


class _Ids(HTMLParser):
    def __init__(self):
        super().__init__()
        self.ids = set()

    def handle_starttag(self, tag, attrs):
        self.ids.update(v for k, v in attrs if k in ("id", "name") and v)


class _RowLinks(HTMLParser):
    """{row id: the pages its links point at} of the table rows that have an id."""
    def __init__(self):
        super().__init__()
        self.rows, self.row = {}, None

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag == "tr":
            self.row = attrs.get("id")
            if self.row:
                self.rows[self.row] = []
        elif tag == "a" and self.row and not attrs.get("href", "#").startswith("#"):
            self.rows[self.row].append(attrs["href"])

    def handle_endtag(self, tag):
        if tag == "tr":
            self.row = None


class _Quiet(http.server.SimpleHTTPRequestHandler):
    """Serves the site silently, keeping every request it answered with an error, the
    browser's own (an icon it looks for) included."""
    errors = []

    def log_message(self, *args):
        pass

    def log_request(self, code="-", size="-"):
        if str(code).isdigit() and int(code) >= 400:
            self.errors.append(f"HTTP {code}: {self.path}")


@pytest.fixture(scope="module")
def site():
    """The built site: `make site` (a no-op when it is up to date)."""
    run = subprocess.run(["make", "--no-print-directory", "site"], cwd=ROOT,
                         capture_output=True, text=True)
    assert run.returncode == 0, f"make site failed:\n{run.stdout}\n{run.stderr}"
    assert (SITE / "index.html").exists()
    return SITE


@pytest.fixture(scope="module")
def server(site):
    handler = functools.partial(_Quiet, directory=str(site))
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{httpd.server_address[1]}/"
    httpd.shutdown()
    httpd.server_close()


@pytest.fixture(scope="module")
def browser(server):
    """A browser context in which only the local server answers; the requests it refused."""
    with sync_playwright() as p, tempfile.TemporaryDirectory() as profile:
        context = p.chromium.launch_persistent_context(
            profile, executable_path=str(CHROMIUM), headless=True, args=FLAGS,
            viewport={"width": 1280, "height": 900})
        blocked = []

        def route(r):
            if r.request.url.startswith(server):
                r.continue_()
            else:
                blocked.append(r.request.url)
                r.abort()

        context.route("**/*", route)
        yield context, blocked
        context.close()


def _visit(context, url, screenshot=None, full_page=False):
    page = context.new_page()
    problems = []
    page.on("console", lambda m: m.type == "error" and problems.append(f"console: {m.text}"))
    page.on("pageerror", lambda e: problems.append(f"page error: {e}"))
    page.on("requestfailed", lambda r: problems.append(f"failed: {r.url} {r.failure}"))
    page.on("response", lambda r: r.status >= 400 and problems.append(f"HTTP {r.status}: {r.url}"))
    page.goto(url, wait_until="load")
    page.wait_for_load_state("networkidle")
    if page.evaluate("() => !!(window.MathJax && MathJax.startup && MathJax.startup.promise)"):
        page.evaluate("() => MathJax.startup.promise")
    state = page.evaluate(PAGE_STATE)
    if screenshot:
        SCREENSHOTS.mkdir(parents=True, exist_ok=True)
        page.screenshot(path=str(SCREENSHOTS / screenshot), full_page=full_page)
    page.close()
    state["problems"] = problems
    return state


@pytest.fixture(scope="module")
def visits(site, server, browser):
    """Every HTML page of the site, visited once: {page file name: what it showed}."""
    context, _ = browser
    pages = sorted(p.name for p in site.glob("*.html"))
    return {name: _visit(context, server + name) for name in pages}


def _content_pages():
    """The pages that must exist: one per executed notebook, the comparison, the equations."""
    names = [p.stem for p in (ROOT / "results" / "notebooks").glob("*.ipynb") if ".tmp." not in p.name]
    return sorted(f"{n}.html" for n in names + ["index", "comparison", "equations"])


def _result_ids():
    with open(ROOT / "results" / "comparison.csv", newline="") as f:
        return [row["id"] for row in csv.DictReader(f)]


def test_every_page_exists(visits):
    missing = sorted(set(_content_pages()) - set(visits))
    assert not missing, f"no page for {missing}"


def test_pages_load_without_error_or_blocked_request(visits, browser):
    _, blocked = browser
    bad = {name: v["problems"] for name, v in visits.items() if v["problems"]}
    assert not bad, bad
    assert not blocked, f"requests outside the site: {sorted(set(blocked))}"
    assert not _Quiet.errors, _Quiet.errors


def test_every_image_loads(visits):
    bad = {name: [i["src"] for i in v["images"] if not i["ok"]] for name, v in visits.items()}
    bad = {k: v for k, v in bad.items() if v}
    assert not bad, bad
    # the gallery and the figure pages do show images
    assert len(visits["index.html"]["images"]) >= len(list((ROOT / "figures").glob("*.png")))
    assert visits[f"{FIGURE_PAGE}.html"]["images"]


def test_internal_links_and_anchors_resolve(visits, server):
    ids = {name: set(v["ids"]) for name, v in visits.items()}
    broken, checked = [], 0
    for name, v in visits.items():
        for href in v["links"]:
            url = urljoin(server + name, href)
            if not url.startswith(server):
                continue
            parts = urlsplit(url)
            target = unquote(parts.path[len(urlsplit(server).path):]) or "index.html"
            path = SITE / target
            if target.endswith("/"):
                path = path / "index.html"
            checked += 1
            if not path.is_file():
                broken.append(f"{name}: {href} (no file {target})")
                continue
            if parts.fragment:
                if target not in ids:
                    parser = _Ids()
                    parser.feed(path.read_text(errors="replace"))
                    ids[target] = parser.ids
                if unquote(parts.fragment) not in ids[target]:
                    broken.append(f"{name}: {href} (no anchor)")
    assert not broken, broken
    assert checked > 1000    # the sidebar alone links every page from every page


def test_every_page_reaches_every_page(visits):
    pages = set(_content_pages())
    for name in pages:
        linked = {urlsplit(h).path for h in visits[name]["links"]}
        assert pages - {name} <= linked, f"{name} does not link {sorted(pages - {name} - linked)}"


def test_every_result_id_has_an_anchor_and_links_its_figure(visits, site):
    comparison = visits["comparison.html"]
    rows = _result_ids()
    assert len(rows) == len(set(rows)) > 0
    missing = [i for i in rows if i not in comparison["ids"]]
    assert not missing, f"no anchor for {missing}"
    assert "comparison.html#" + RESULT_ID in visits["fig08.html"]["links"]
    # every figure page links each of its rows, and the comparison links back to the page
    for fig in sorted(n for n in visits if re.fullmatch(r"fig\d+\.html", n)):
        own = [h for h in visits[fig]["links"] if h.startswith("comparison.html#")]
        for href in own:
            assert href.split("#", 1)[1] in rows, href
    # every row links a page of the site (its figure's, or the study its note names)
    parser = _RowLinks()
    parser.feed((site / "comparison.html").read_text())
    assert set(parser.rows) == set(rows)
    unlinked = [i for i, hrefs in parser.rows.items() if not any(h.endswith(".html") for h in hrefs)]
    assert not unlinked, f"rows linking no page: {unlinked}"
    assert f"{RESULT_ID.split('.')[0]}.html" in parser.rows[RESULT_ID]


def test_math_is_rendered(visits):
    for name, v in visits.items():
        raw = RAW_TEX.findall(v["text"])
        assert not raw, (name, raw[:5])
        assert not v["math_unrendered"], (name, v["math_unrendered"])
        assert v["math_errors"] == 0, name
    assert visits["equations.html"]["math"] > 10
    assert visits["fig05.html"]["math"] > 0      # a notebook's computed markdown holds math too


def test_search_finds_a_figure(browser, server):
    context, _ = browser
    page = context.new_page()
    errors = []
    page.on("console", lambda m: m.type == "error" and errors.append(m.text))
    page.goto(server + "search.html?q=" + FIGURE_QUERY.replace(" ", "+"))
    # Sphinx's search retitles its results "Search Results" once it has listed them all
    page.wait_for_function("() => (document.querySelector('#search-results h2') || {})"
                           ".innerText === 'Search Results'", timeout=20000)
    hits = page.eval_on_selector_all("#search-results ul.search li a",
                                     "els => els.map(a => a.getAttribute('href'))")
    page.close()
    assert not errors
    assert hits and urlsplit(hits[0]).path == f"{FIGURE_FOUND}.html", hits


def test_screenshots(browser, server):
    context, _ = browser
    # the whole landing page (its gallery), the top of a figure page and of the comparison, and
    # the comparison opened at one result id's anchor
    shots = {"landing.png": ("index.html", True), "figure.png": ("fig08.html", False),
             "comparison.png": ("comparison.html", False),
             "comparison-row.png": (f"comparison.html#{RESULT_ID}", False)}
    for png, (url, full_page) in shots.items():
        state = _visit(context, server + url, screenshot=png, full_page=full_page)
        assert not state["problems"], state["problems"]
        assert (SCREENSHOTS / png).stat().st_size > 10_000
