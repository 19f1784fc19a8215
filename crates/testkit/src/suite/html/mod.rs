//! The HTML report of a suite run (`ashlight test --html DIR`): one self-contained
//! `DIR/index.html` — images embedded as data URIs, the style and script inline, no network —
//! that works from `file://`. Per failed test: the golden and the render under a slider and a
//! toggle, the FLIP error map, every figure against its threshold, and the command that
//! blesses it; passed tests are collapsed. Described in `docs/render-tests.md`.

use super::compare::Comparison;
use super::report::{Outcome, Report, TestResult};
use super::SuiteError;
use base64::Engine as _;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

const STYLE: &str = include_str!("report.css");
const SCRIPT: &str = include_str!("report.js");
/// The file the report is written to, inside the folder given.
pub const HTML_FILE: &str = "index.html";
/// Images are shown at an integer zoom up to this many CSS pixels wide.
const SHOWN_WIDTH: u32 = 384;

/// `text` with `&`, `<`, `>`, `"` and `'` escaped for HTML text and attribute values.
fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// A PNG file as a data URI, with its size.
struct Embedded {
    uri: String,
    width: u32,
    height: u32,
}

impl Embedded {
    /// The PNG at `path`; `None` when it cannot be read or is not a PNG (the report then says
    /// the image is missing rather than failing).
    fn png(path: &Path) -> Option<Self> {
        let bytes = std::fs::read(path).ok()?;
        let info = png::Decoder::new(std::io::Cursor::new(&bytes))
            .read_info()
            .ok()?
            .info()
            .clone();
        let uri = format!(
            "data:image/png;base64,{}",
            base64::engine::general_purpose::STANDARD.encode(&bytes)
        );
        Some(Self {
            uri,
            width: info.width,
            height: info.height,
        })
    }

    /// The CSS size it is shown at: an integer zoom that keeps pixels square.
    fn shown(&self) -> (u32, u32) {
        let zoom = (SHOWN_WIDTH / self.width.max(1)).clamp(1, 4);
        (self.width * zoom, self.height * zoom)
    }

    fn img(&self, class: &str, alt: &str) -> String {
        let (w, h) = self.shown();
        format!(
            r#"<img class="{class}" src="{}" width="{w}" height="{h}" alt="{}">"#,
            self.uri,
            escape(alt)
        )
    }
}

/// A table row: what was measured, its value, its limit, and whether it is over.
fn row(out: &mut String, measure: &str, value: String, max: String, over: bool) {
    let class = if over { r#" class="over""# } else { "" };
    let _ = write!(
        out,
        "<tr{class}><td>{measure}</td><td>{value}</td><td>≤ {max}</td></tr>"
    );
}

/// Every measured figure against its threshold.
fn figures_table(c: &Comparison) -> String {
    let t = &c.thresholds;
    let violations = c.violations();
    let mut out = String::from(
        r#"<table class="figures"><tr><th>measure</th><th>value</th><th>threshold</th></tr>"#,
    );
    let over = |key: &str| violations.contains(&key);
    row(
        &mut out,
        "FLIP mean",
        format!("{:.6}", c.flip.mean),
        t.flip_mean.to_string(),
        over("flip_mean"),
    );
    row(
        &mut out,
        &format!("FLIP p{}", t.percentile),
        format!("{:.6}", c.flip.percentile),
        t.flip_percentile.to_string(),
        over("flip_percentile"),
    );
    if let Some(max) = t.max_abs_diff {
        row(
            &mut out,
            "largest channel difference",
            c.max_abs_diff.to_string(),
            max.to_string(),
            over("max_abs_diff"),
        );
    }
    if let Some(max) = t.max_failing_fraction {
        row(
            &mut out,
            &format!("pixels off by more than {}", t.pixel_tolerance),
            format!("{:.5}", c.failing_fraction),
            max.to_string(),
            over("max_failing_fraction"),
        );
    }
    out.push_str("</table>");
    out
}

fn figure(image: &str, caption: &str) -> String {
    format!(
        "<figure>{image}<figcaption>{}</figcaption></figure>",
        escape(caption)
    )
}

/// The golden and the render one over the other, with the slider and the toggle.
fn comparison_widget(name: &str, golden: &Embedded, actual: &Embedded) -> String {
    let (w, h) = golden.shown();
    format!(
        r#"<figure class="compare" data-test="{name}"><div class="stack" style="width:{w}px;height:{h}px">{}{}</div><div class="controls"><input class="slider" type="range" min="0" max="100" value="50" aria-label="golden | actual"><button class="toggle" type="button">toggle</button><span class="showing"></span></div><figcaption>left: golden, right: actual</figcaption></figure>"#,
        golden.img("golden", &format!("{name}: golden")),
        actual.img("actual", &format!("{name}: actual")),
        name = escape(name),
    )
}

/// The images of a test that did not pass: the comparison when both exist (side by side
/// when their sizes differ), else whichever exists, and the FLIP map.
fn failure_images(result: &TestResult) -> String {
    let golden = Embedded::png(&result.golden);
    let actual = result.actual.as_deref().and_then(Embedded::png);
    let name = &result.name;
    let mut out = String::from(r#"<div class="images">"#);
    match (&golden, &actual) {
        (Some(g), Some(a)) if (g.width, g.height) == (a.width, a.height) => {
            out.push_str(&comparison_widget(name, g, a));
        }
        _ => {
            if let Some(g) = &golden {
                out.push_str(&figure(
                    &g.img("pixels", &format!("{name}: golden")),
                    "golden",
                ));
            }
            if let Some(a) = &actual {
                out.push_str(&figure(
                    &a.img("pixels", &format!("{name}: actual")),
                    "actual",
                ));
            }
        }
    }
    if let Some(d) = result.difference.as_deref().and_then(Embedded::png) {
        out.push_str(&figure(
            &d.img("pixels", &format!("{name}: FLIP error")),
            "FLIP error map (bright: larger error)",
        ));
    }
    out.push_str("</div>");
    out
}

fn paths_line(result: &TestResult) -> String {
    let golden = Some(&result.golden).filter(|g| g.is_file());
    let files: Vec<String> = golden
        .into_iter()
        .chain(result.images_written())
        .map(|p| format!("<code>{}</code>", escape(&p.display().to_string())))
        .collect();
    format!(r#"<p class="files">files: {}</p>"#, files.join(", "))
}

/// A test that failed or has no golden: open, with everything there is to see.
fn open_section(report: &Report, result: &TestResult) -> String {
    let (class, status, reason) = match &result.outcome {
        Outcome::Failed { reason, .. } => ("failed", "FAILED", reason.clone()),
        _ => (
            "missing",
            "missing",
            "no golden (run with --bless to create it)".to_owned(),
        ),
    };
    let mut out = format!(
        r#"<section class="test {class}" id="{id}"><h2><span class="status">{status}</span> {name}</h2><p>{reason}</p><p class="scene">scene <code>{scene}</code>, {ms:.0} ms</p>"#,
        id = escape(&format!("test-{}", result.name)),
        name = escape(&result.name),
        reason = escape(&reason),
        scene = escape(&result.scene),
        ms = result.render_ms + result.judge_ms,
    );
    if let Some(c) = result.comparison() {
        out.push_str(&figures_table(c));
    }
    out.push_str(&failure_images(result));
    out.push_str(&paths_line(result));
    if result.actual.is_some() {
        let _ = write!(
            out,
            r#"<p>to accept the render as the golden:</p><code class="command">{}</code>"#,
            escape(&report.bless_command(&result.name))
        );
    }
    out.push_str("</section>");
    out
}

/// A test that passed (or was blessed): collapsed, its figures and golden inside.
fn collapsed_entry(result: &TestResult) -> String {
    let figures =
        result
            .comparison()
            .map(|c| c.figures())
            .unwrap_or_else(|| match result.outcome {
                Outcome::Blessed { changed: true } => "golden written".into(),
                _ => "golden unchanged".into(),
            });
    let mut out = format!(
        r#"<details class="test passed"><summary><span class="status">ok</span> {} <small>{}</small></summary>"#,
        escape(&result.name),
        escape(&figures)
    );
    if let Some(c) = result.comparison() {
        out.push_str(&figures_table(c));
    }
    if let Some(g) = Embedded::png(&result.golden) {
        out.push_str(&figure(
            &g.img("pixels", &format!("{}: golden", result.name))
                .replace("<img ", r#"<img loading="lazy" "#),
            "golden (the render is within the thresholds)",
        ));
    }
    out.push_str(&paths_line(result));
    out.push_str("</details>");
    out
}

fn header(report: &Report) -> String {
    let mut out = format!(
        r#"<h1>Render tests: {}</h1><p class="meta">{} · {} job(s) · {:.1} s</p>"#,
        escape(&report.manifest.display().to_string()),
        escape(&report.driver),
        report.jobs,
        report.elapsed.as_secs_f64(),
    );
    if let Some(w) = &report.driver_warning {
        let _ = write!(
            out,
            r#"<p class="banner warning">warning: {}</p>"#,
            escape(w)
        );
    }
    if report.validation_errors > 0 {
        let _ = write!(
            out,
            r#"<p class="banner error">the Vulkan validation layer reported {} error(s): {}</p>"#,
            report.validation_errors,
            escape(&report.validation_messages.join(" | "))
        );
    }
    let failed_class = if report.failed() > 0 {
        "failed"
    } else {
        "passed"
    };
    let _ = write!(
        out,
        r#"<p class="summary"><span class="{failed_class}">{}</span></p>"#,
        escape(&report.summary_line())
    );
    out
}

/// The report page.
pub fn html_page(report: &Report) -> String {
    let mut body = header(report);
    let (passed, open): (Vec<&TestResult>, Vec<&TestResult>) =
        report.results.iter().partition(|r| r.passed());
    for result in open {
        body.push_str(&open_section(report, result));
    }
    if !passed.is_empty() {
        let _ = write!(body, "<h2>Passed ({})</h2>", passed.len());
        for result in passed {
            body.push_str(&collapsed_entry(result));
        }
    }
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{}</title><style>{STYLE}</style></head><body>{body}<pre id=\"self-test\"></pre><script>{SCRIPT}</script></body></html>\n",
        escape(&format!("ashlight test: {}", report.summary_line())),
    )
}

/// Writes the report page to `dir/index.html` (creating `dir`); returns its path.
pub fn write_html_report(report: &Report, dir: &Path) -> Result<PathBuf, SuiteError> {
    let path = dir.join(HTML_FILE);
    super::judge::write_file(&path, html_page(report).as_bytes())?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escaping_leaves_no_markup() {
        assert_eq!(
            escape(r#"<a href="x">&'</a>"#),
            "&lt;a href=&quot;x&quot;&gt;&amp;&#39;&lt;/a&gt;"
        );
    }
}
