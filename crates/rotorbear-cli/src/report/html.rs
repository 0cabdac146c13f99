//! The report as HTML: the Markdown's content, each figure inlined as a thumbnail drawn at
//! the size it is shown (its text legible there) and linked to its full-resolution file in
//! `figures/` (a relative link: the page works wherever it is copied with that folder), or,
//! self-contained, to a full-resolution copy inlined in the page.
//!
//! The Markdown it reads is the report's own: `#`/`##` headings, paragraphs, `- ` lists,
//! tables, lines of images (shown side by side), raw HTML lines (the summary box, the
//! contents), and inline `[text](href)`, `**bold**`, `*italic*`, `` `code` `` and
//! `<a id="…"></a>` anchors.

use super::summary::heading_id;
use crate::CliError;
use rayon::prelude::*;
use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::Path;

/// Widest thumbnail embedded in report.html (px): one of the two columns of a row of
/// figures on the 1400 px page; each figure is drawn again at this width for it, its text as
/// large as on a figure that size, and its full resolution is one click away.
pub(crate) const THUMBNAIL_WIDTH: u32 = 680;

const STYLE: &str = "body{font-family:sans-serif;max-width:1400px;margin:1.5em auto;padding:0 12px;line-height:1.4;color:#222}\
h2{margin-top:1.8em;border-bottom:1px solid #ccc}\
table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:3px 6px;font-size:90%;vertical-align:top}\
.agrees{background:#dff0d8}.differs{background:#f8d7da}.fragile{background:#fff3cd}\
.summary{border:2px solid #5a8;background:#f4faf6;padding:2px 16px;margin:1em 0;border-radius:6px}\
.summary table{background:#fff}.summary .row{grid-template-columns:repeat(2,minmax(0,1fr))}\
nav.toc{background:#f6f6f6;padding:2px 16px;margin:1em 0}nav.toc ul{margin:0.3em 0}\
.row{display:grid;grid-template-columns:repeat(auto-fit,minmax(min(100%,560px),1fr));gap:12px;margin:6px 0 14px}\
figure{margin:0}figure img{width:100%;max-width:680px;height:auto;border:1px solid #ddd}\
figcaption{font-size:85%;color:#555}\
.full{display:none;position:fixed;inset:0;background:rgba(0,0,0,.8);overflow:auto;z-index:9;padding:10px}\
.full:target{display:block}.full img{max-width:none;background:#fff}";

/// The HTML page of the Markdown report `md` whose figures are under `out`; with
/// `self_contained`, the full-resolution figures are inlined too.
pub(crate) fn html(out: &Path, md: &str, self_contained: bool) -> Result<String, CliError> {
    let mut sources: Vec<String> = Vec::new();
    for line in md.lines() {
        for (_, src) in images(line).unwrap_or_default() {
            if !sources.contains(&src) {
                sources.push(src);
            }
        }
    }
    // each figure's thumbnail (and full file) on its own: in parallel, used in page order
    let inlined: Vec<Result<Inlined, CliError>> = sources
        .par_iter()
        .map(|src| inline(out, src, self_contained))
        .collect();
    let mut figures: HashMap<&str, (usize, Inlined)> = HashMap::new();
    for (k, (src, i)) in sources.iter().zip(inlined).enumerate() {
        figures.insert(src.as_str(), (k, i?));
    }
    let mut html = format!("<!doctype html><html><head><meta charset=\"utf-8\"><meta name=\"viewport\" content=\"width=device-width\"><title>rotorbear reproduction</title><style>{STYLE}</style></head><body>\n");
    let mut in_table = false;
    let mut in_list = false;
    for line in md.lines() {
        let is_row = line.starts_with('|');
        if in_table && !is_row {
            html.push_str("</table>\n");
            in_table = false;
        }
        let is_item = line.starts_with("- ");
        if in_list && !is_item {
            html.push_str("</ul>\n");
            in_list = false;
        }
        if let Some(imgs) = images(line) {
            html.push_str("<div class=\"row\">");
            for (alt, src) in imgs {
                let (k, fig) = &figures[src.as_str()];
                let href = if self_contained {
                    format!("#full-{k}")
                } else {
                    src.clone()
                };
                let _ = write!(html, "<figure><a href=\"{href}\"><img alt=\"{a}\" width=\"{}\" height=\"{}\" src=\"data:image/png;base64,{}\"></a><figcaption>{a} — click for full resolution</figcaption></figure>", fig.size.0, fig.size.1, fig.thumbnail, a = escape(&alt));
            }
            html.push_str("</div>\n");
        } else if line.starts_with('<') {
            let _ = writeln!(html, "{line}");
        } else if is_row {
            if line.contains("| --- ") {
                continue;
            }
            let tag = if in_table { "td" } else { "th" };
            if !in_table {
                html.push_str("<table>\n");
                in_table = true;
            }
            html.push_str("<tr>");
            for cell in line.trim().trim_matches('|').split(" | ") {
                let c = cell.trim();
                let class = match c {
                    "agrees" | "differs" | "fragile" => format!(" class=\"{c}\""),
                    _ => String::new(),
                };
                let _ = write!(html, "<{tag}{class}>{}</{tag}>", inline_md(c));
            }
            html.push_str("</tr>\n");
        } else if let Some(h) = line.strip_prefix("## ") {
            let _ = writeln!(html, "<h2 id=\"{}\">{}</h2>", heading_id(h), inline_md(h));
        } else if let Some(h) = line.strip_prefix("# ") {
            let _ = writeln!(html, "<h1>{}</h1>", inline_md(h));
        } else if let Some(item) = line.strip_prefix("- ") {
            if !in_list {
                html.push_str("<ul>\n");
                in_list = true;
            }
            let _ = writeln!(html, "<li>{}</li>", inline_md(item));
        } else if !line.is_empty() {
            let _ = writeln!(html, "<p>{}</p>", inline_md(line));
        }
    }
    if in_table {
        html.push_str("</table>\n");
    }
    if in_list {
        html.push_str("</ul>\n");
    }
    if self_contained {
        // one full-resolution copy per figure, shown over the page when its thumbnail is
        // clicked (CSS :target), closed by a click on it
        for src in &sources {
            let (k, fig) = &figures[src.as_str()];
            if let Some(full) = &fig.full {
                let _ = writeln!(html, "<div class=\"full\" id=\"full-{k}\"><a href=\"#close\"><img alt=\"{}\" src=\"data:image/png;base64,{full}\"></a></div>", escape(src));
            }
        }
    }
    html.push_str("</body></html>\n");
    Ok(html)
}

/// A figure as the page inlines it.
struct Inlined {
    /// The thumbnail, base64.
    thumbnail: String,
    /// The thumbnail's width and height (px).
    size: (u32, u32),
    /// The full-resolution PNG, base64, in a self-contained page.
    full: Option<String>,
}

/// The thumbnail (and, `full`, the file) of the figure `src` under `out`.
fn inline(out: &Path, src: &str, full: bool) -> Result<Inlined, CliError> {
    let path = out.join(src);
    // the one kept when this run drew the figure, else made from the file
    let kept = rotorbear_plot::take_thumbnail(&path, THUMBNAIL_WIDTH);
    let bytes = if full || kept.is_none() {
        Some(std::fs::read(&path).map_err(|e| CliError::io(Path::new(src), e))?)
    } else {
        None
    };
    let thumb = match (kept, &bytes) {
        (Some(t), _) => t,
        (None, Some(b)) => {
            rotorbear_plot::png_thumbnail(b, THUMBNAIL_WIDTH, &path).map_err(CliError::Plot)?
        }
        (None, None) => unreachable!("the file is read when no thumbnail was kept"),
    };
    let dim = |i: usize| u32::from_be_bytes([thumb[i], thumb[i + 1], thumb[i + 2], thumb[i + 3]]);
    Ok(Inlined {
        size: (dim(16), dim(20)),
        thumbnail: base64(&thumb),
        full: bytes.filter(|_| full).map(|b| base64(&b)),
    })
}

/// The images of a line made only of `![alt](src)` images (separated by spaces), as
/// (alt, src); `None` for any other line.
fn images(line: &str) -> Option<Vec<(String, String)>> {
    let mut rest = line.trim();
    if !rest.starts_with("![") {
        return None;
    }
    let mut v = Vec::new();
    while !rest.is_empty() {
        let r = rest.strip_prefix("![")?;
        let (alt, r) = r.split_once("](")?;
        let (src, r) = r.split_once(')')?;
        v.push((alt.to_string(), src.to_string()));
        rest = r.trim_start();
    }
    Some(v)
}

/// One line of Markdown text as HTML: escaped, with links, anchors, bold, italic and code.
fn inline_md(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 16);
    let mut rest = s;
    let (mut bold, mut italic, mut code) = (false, false, false);
    while let Some(c) = rest.chars().next() {
        if let Some(r) = rest.strip_prefix("<a id=\"") {
            if let Some((id, r)) = r.split_once("\"></a>") {
                let _ = write!(out, "<a id=\"{}\"></a>", escape(id));
                rest = r;
                continue;
            }
        }
        if c == '[' && !code {
            if let Some((text, r)) = rest[1..].split_once("](") {
                if let Some((href, r)) = r.split_once(')') {
                    if !text.contains('[') {
                        let _ = write!(out, "<a href=\"{}\">{}</a>", escape(href), inline_md(text));
                        rest = r;
                        continue;
                    }
                }
            }
        }
        if let Some(r) = rest.strip_prefix("**").filter(|_| !code) {
            out.push_str(if bold { "</b>" } else { "<b>" });
            bold = !bold;
            rest = r;
            continue;
        }
        match c {
            '`' => {
                out.push_str(if code { "</code>" } else { "<code>" });
                code = !code;
            }
            '*' if !code && (italic || rest[1..].contains('*')) => {
                out.push_str(if italic { "</i>" } else { "<i>" });
                italic = !italic;
            }
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            c => out.push(c),
        }
        rest = &rest[c.len_utf8()..];
    }
    for (open, tag) in [(code, "</code>"), (italic, "</i>"), (bold, "</b>")] {
        if open {
            out.push_str(tag);
        }
    }
    out
}

fn base64(bytes: &[u8]) -> String {
    const T: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for c in bytes.chunks(3) {
        let n = (c[0] as u32) << 16
            | (*c.get(1).unwrap_or(&0) as u32) << 8
            | *c.get(2).unwrap_or(&0) as u32;
        for (i, shift) in [18, 12, 6, 0].into_iter().enumerate() {
            if i <= c.len() {
                s.push(T[(n >> shift & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inline_markdown_becomes_links_anchors_and_emphasis() {
        assert_eq!(
            inline_md("<a id=\"claim-3\"></a>x < 2 ([Fig. 7](#fig-7)) **b** *i* `c*`"),
            "<a id=\"claim-3\"></a>x &lt; 2 (<a href=\"#fig-7\">Fig. 7</a>) <b>b</b> <i>i</i> <code>c*</code>"
        );
        assert_eq!(inline_md("a * b"), "a * b");
    }

    #[test]
    fn a_line_of_images_is_a_row_and_other_lines_are_not() {
        assert_eq!(
            images("![a b](figures/x.png) ![c](figures/y.png)"),
            Some(vec![
                ("a b".into(), "figures/x.png".into()),
                ("c".into(), "figures/y.png".into())
            ])
        );
        assert_eq!(images("![a](x.png) and text"), None);
        assert_eq!(images("text"), None);
    }
}
