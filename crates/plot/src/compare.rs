//! A before/after comparison (`tripod optimize`): Figure 3 of each run and
//! a self-contained page with the comparison table and both figures.

use crate::{Error, Made, Output, Run};
use base64::Engine as _;
use std::fmt::Write as _;
use tripod_config::fmt::markup as esc;

/// Figure 3 of `run` as `{stem}.png` and `{stem}.svg` (the drawing of
/// [`crate::render_all`]'s `figure3`), with `title` before the run's line.
pub fn figure3_files(run: &Run, stem: &str, title: &str) -> Result<[Output; 2], Error> {
    crate::ensure_font()?;
    let mut made = Made::of(&run.settings);
    made.line = format!("{title}: {}", made.line);
    let r = crate::pictures::figure3::figure3(run, &made)?;
    Ok([
        Output {
            name: format!("{stem}.png"),
            bytes: r.png,
        },
        Output {
            name: format!("{stem}.svg"),
            bytes: r.svg.into_bytes(),
        },
    ])
}

/// What the comparison page shows.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison<'a> {
    /// The page's heading.
    pub title: String,
    /// Lines under the heading (the command, the result in words).
    pub notes: Vec<String>,
    /// The table's header cells.
    pub header: Vec<String>,
    /// The table's rows (the first cell left-aligned).
    pub rows: Vec<Vec<String>>,
    /// Pictures (caption, PNG bytes, file beside the page), in order.
    pub images: Vec<(String, &'a [u8], String)>,
}

/// The page as one self-contained HTML document (PNGs as data URIs).
pub fn comparison_html(c: &Comparison<'_>) -> String {
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{}</title>\n<style>{CSS}</style></head><body>\n<h1>{}</h1>\n",
        esc(&c.title),
        esc(&c.title)
    );
    for n in &c.notes {
        let _ = writeln!(h, "<p class=\"sub\">{}</p>", esc(n));
    }
    h.push_str("<h2>Before and after</h2>\n<table><tr>");
    for (k, cell) in c.header.iter().enumerate() {
        let class = if k == 0 { " class=\"l\"" } else { "" };
        let _ = write!(h, "<th{class}>{}</th>", esc(cell));
    }
    h.push_str("</tr>\n");
    for row in &c.rows {
        h.push_str("<tr>");
        for (k, cell) in row.iter().enumerate() {
            let class = if k == 0 { " class=\"l\"" } else { "" };
            let _ = write!(h, "<td{class}>{}</td>", esc(cell));
        }
        h.push_str("</tr>\n");
    }
    h.push_str("</table>\n");
    for (caption, png, file) in &c.images {
        let _ = write!(
            h,
            "<h2>{}</h2>\n<p class=\"full\">{}</p>\n<div class=\"fig\"><img alt=\"{}\" src=\"data:image/png;base64,{}\"></div>\n",
            esc(caption),
            esc(file),
            esc(caption),
            base64::engine::general_purpose::STANDARD.encode(png)
        );
    }
    h.push_str("</body></html>\n");
    h
}

const CSS: &str = r#"
body{font-family:"DejaVu Sans",Verdana,Arial,sans-serif;margin:0;padding:0 18px 40px;color:#222;background:#fafafa}
h1{font-size:22px;margin:14px 0 2px}h2{font-size:19px;margin:26px 0 8px;border-bottom:1px solid #ddd;padding-bottom:4px}
.sub{color:#555;font-size:14px;margin:4px 0}
.full{font-size:12px;color:#555;margin:2px 0 10px}
.fig{background:#fff;border:1px solid #ddd;max-width:1600px}
.fig img{width:100%;height:auto;display:block}
table{border-collapse:collapse;font-size:13px;background:#fff}
th,td{border:1px solid #ddd;padding:3px 7px;text-align:right;font-variant-numeric:tabular-nums}
th{background:#f0f0f0}td.l,th.l{text-align:left}
"#;
