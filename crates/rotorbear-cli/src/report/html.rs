//! The report as HTML: the Markdown's content, figures inlined as thumbnails so that the page
//! opens offline.

use crate::CliError;
use rayon::prelude::*;
use std::fmt::Write as _;
use std::path::Path;

/// The HTML page of the Markdown report `md` whose figures are under `out`.
pub(crate) fn html(out: &Path, md: &str) -> Result<String, CliError> {
    let mut html = String::from("<!doctype html><html><head><meta charset=\"utf-8\"><title>rotorbear reproduction</title><style>body{font-family:sans-serif;max-width:1100px;margin:2em auto;line-height:1.4}table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:3px 6px;font-size:90%}.agrees{background:#dff0d8}.differs{background:#f8d7da}img{max-width:100%;border:1px solid #ddd;margin:6px 0}</style></head><body>\n");
    let figure_src = |line: &str| -> Option<String> {
        line.strip_prefix("![")
            .and_then(|l| l.split_once("]("))
            .map(|(_, s)| s.trim_end_matches(')').to_string())
    };
    // each figure's thumbnail (decode, box filter, encode) on its own: in parallel, used in
    // the page's order
    let sources: Vec<String> = md.lines().filter_map(figure_src).collect();
    let thumbnails: Vec<Result<String, CliError>> = sources
        .par_iter()
        .map(|src| {
            let path = out.join(src);
            // the one kept when this run drew the figure, else made from the file
            if let Some(thumb) = rotorbear_plot::take_thumbnail(&path, THUMBNAIL_WIDTH) {
                return Ok(base64(&thumb));
            }
            let bytes = std::fs::read(&path).map_err(|e| CliError::io(Path::new(src), e))?;
            let thumb = rotorbear_plot::png_thumbnail(&bytes, THUMBNAIL_WIDTH, &path)
                .map_err(CliError::Plot)?;
            Ok(base64(&thumb))
        })
        .collect();
    let mut thumbnails = thumbnails.into_iter();
    let mut in_table = false;
    for line in md.lines() {
        if let Some(src) = figure_src(line) {
            let thumb = thumbnails.next().expect("one thumbnail per figure line")?;
            let _ = writeln!(html, "<figure><a href=\"{src}\"><img alt=\"{src}\" src=\"data:image/png;base64,{thumb}\"></a><figcaption>{} (click for full resolution)</figcaption></figure>", html_escape(&src));
            continue;
        }
        if line.starts_with('|') {
            if line.contains("| --- ") {
                continue;
            }
            let tag = if in_table { "td" } else { "th" };
            if !in_table {
                html.push_str("<table>\n");
                in_table = true;
            }
            html.push_str("<tr>");
            for cell in line.trim_matches('|').split(" | ") {
                let c = cell.trim();
                let class = if c == "agrees" || c == "differs" {
                    format!(" class=\"{c}\"")
                } else {
                    String::new()
                };
                let _ = write!(
                    html,
                    "<{tag}{class}>{}</{tag}>",
                    html_escape(c).replace('`', "")
                );
            }
            html.push_str("</tr>\n");
            continue;
        }
        if in_table {
            html.push_str("</table>\n");
            in_table = false;
        }
        if let Some(h) = line.strip_prefix("## ") {
            let _ = writeln!(html, "<h2>{}</h2>", html_escape(h));
        } else if let Some(h) = line.strip_prefix("# ") {
            let _ = writeln!(html, "<h1>{}</h1>", html_escape(h));
        } else if let Some(item) = line.strip_prefix("- ") {
            let _ = writeln!(html, "<p>• {}</p>", html_escape(item));
        } else if !line.is_empty() {
            let _ = writeln!(html, "<p>{}</p>", html_escape(line).replace('`', ""));
        }
    }
    if in_table {
        html.push_str("</table>\n");
    }
    html.push_str("</body></html>\n");
    Ok(html)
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

/// Widest thumbnail embedded in report.html (px; the page is 1100 px wide): figures are
/// shrunk by the smallest integer factor that fits, the full-resolution PNG is one click away.
pub(crate) const THUMBNAIL_WIDTH: u32 = 1100;

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
