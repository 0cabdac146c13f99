//! report.html in a browser: headless Chromium (Debian's `chromium`) opens a copy of the
//! report taken with its `figures/` folder and a script of the test writes into the page
//! what it finds (every image loaded, every contents link's target, where the summary box
//! is); `--dump-dom` hands the page back. Without Chromium the check is skipped with a
//! message, unless `ROTORBEAR_REQUIRE_BROWSER=1` (CI sets it), where it fails.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// What the page's script writes: one JSON object between the markers.
const SCRIPT: &str = r##"<script>
window.addEventListener('load', () => {
  const imgs = [...document.images];
  const broken = imgs.filter(i => !(i.complete && i.naturalWidth > 0)).map(i => i.alt);
  const toc = [...document.querySelectorAll('nav.toc a[href^="#"]')];
  const missing = toc.map(a => a.getAttribute('href').slice(1)).filter(id => !document.getElementById(id));
  const inner = [...document.querySelectorAll('a[href^="#"]')].map(a => a.getAttribute('href').slice(1))
    .filter(id => id !== 'close' && !document.getElementById(id));
  const s = document.getElementById('summary');
  const box = s ? s.getBoundingClientRect() : null;
  const r = {images: imgs.length, broken, toc: toc.length, missing, unresolved: inner,
    summary_top: box ? box.top + window.scrollY : -1,
    summary_images: s ? s.querySelectorAll('img').length : 0};
  const out = document.createElement('pre');
  // the markers split, so that the script's own text (in the dump too) holds neither
  out.textContent = 'RB' + 'CHECK' + JSON.stringify(r) + 'RB' + 'END';
  document.body.appendChild(out);
});
</script>"##;

/// The Chromium on PATH, if any.
fn chromium() -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .flat_map(|d| ["chromium", "chromium-browser"].map(|n| d.join(n)))
        .find(|p| p.is_file())
}

/// Copies report.html and figures/ of `out` into `to`.
fn copy_report(out: &Path, to: &Path) {
    std::fs::copy(out.join("report.html"), to.join("report.html")).unwrap();
    std::fs::create_dir_all(to.join("figures")).unwrap();
    for e in std::fs::read_dir(out.join("figures")).unwrap() {
        let e = e.unwrap();
        std::fs::copy(e.path(), to.join("figures").join(e.file_name())).unwrap();
    }
}

/// The `href`s of `html` that are not anchors in the page.
pub fn file_links(html: &str) -> Vec<&str> {
    html.split("href=\"")
        .skip(1)
        .filter_map(|l| l.split('"').next())
        .filter(|h| !h.starts_with('#'))
        .collect()
}

/// Checks the report under `out` (of `reproduce --quick`) as a reader's browser shows it,
/// from a copy elsewhere with its figures/ folder: every link to a file resolves there, every
/// image loaded, every contents link and in-page link has its target, and the summary box
/// (with its two diagrams) starts within the first 1200 px of a 1200 px wide window.
pub fn check_report_in_browser(out: &Path) {
    let copy = tempfile::tempdir().unwrap();
    copy_report(out, copy.path());
    let html = std::fs::read_to_string(copy.path().join("report.html")).unwrap();
    let links = file_links(&html);
    assert!(!links.is_empty(), "no links to the full-resolution figures");
    for l in &links {
        assert!(!l.starts_with('/') && !l.contains(':'), "{l}: not relative");
        assert!(copy.path().join(l).is_file(), "{l}: broken in the copy");
    }
    let Some(bin) = chromium() else {
        if std::env::var("ROTORBEAR_REQUIRE_BROWSER").as_deref() == Ok("1") {
            panic!("no chromium on PATH, and ROTORBEAR_REQUIRE_BROWSER=1 requires the browser check of report.html");
        }
        eprintln!("skipped: the browser check of report.html (no chromium on PATH; install Debian's `chromium`, CI requires it with ROTORBEAR_REQUIRE_BROWSER=1)");
        return;
    };
    let page = copy.path().join("check.html");
    std::fs::write(&page, html.replace("</body>", &format!("{SCRIPT}</body>"))).unwrap();
    let mut child = Command::new(&bin)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--no-first-run",
            "--disable-extensions",
            "--disable-background-networking",
            "--disable-component-update",
            "--window-size=1200,1200",
        ])
        .arg(format!(
            "--user-data-dir={}",
            copy.path().join("profile").display()
        ))
        .arg("--dump-dom")
        .arg(format!("file://{}", page.display()))
        // into a file: the dump (MBs of inlined images) would fill a pipe nobody reads
        // while the test waits
        .stdout(std::fs::File::create(copy.path().join("dom.html")).unwrap())
        .stderr(Stdio::null())
        .spawn()
        .expect("chromium starts");
    // a hung browser fails the test instead of stalling it
    let started = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if started.elapsed() > Duration::from_secs(180) {
            let _ = child.kill();
            panic!("chromium did not finish within 180 s");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let dom = std::fs::read(copy.path().join("dom.html")).unwrap();
    let dom = String::from_utf8_lossy(&dom);
    let json = dom
        .split("RBCHECK")
        .nth(1)
        .and_then(|r| r.split("RBEND").next())
        .unwrap_or_else(|| {
            panic!(
                "the page's check did not run: {}",
                &dom[..dom.len().min(400)]
            )
        });
    let r: serde_json::Value = serde_json::from_str(json).unwrap();
    let n = html.matches("<img ").count();
    assert!(n > 0);
    assert_eq!(r["images"], n, "{r}");
    assert_eq!(
        r["broken"],
        serde_json::json!([]),
        "images that did not load: {r}"
    );
    assert!(r["toc"].as_u64().unwrap() >= 10, "contents: {r}");
    assert_eq!(
        r["missing"],
        serde_json::json!([]),
        "contents links without a target: {r}"
    );
    assert_eq!(
        r["unresolved"],
        serde_json::json!([]),
        "in-page links without a target: {r}"
    );
    let top = r["summary_top"].as_f64().unwrap();
    assert!((0.0..1200.0).contains(&top), "summary box at {top} px: {r}");
    assert_eq!(r["summary_images"], 2, "{r}");
}
