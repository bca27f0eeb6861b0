//! `report.html`: one self-contained page with a study's inputs, summary
//! numbers, tables and plots.
//!
//! Self-contained means no external resource of any kind: styles are inline,
//! SVG plots are inlined as markup, PNG images are `data:` URIs, and a
//! Content-Security-Policy (`default-src 'none'`) makes the browser refuse
//! anything else. A page has no script, except the one player of its
//! animations ([`crate::animation::PLAYER`]) when it has any, which the
//! policy allows by its hash and nothing else. Every text given is HTML-escaped; figures
//! are checked to be plain images. The page holds no time stamp of its own,
//! so the same inputs give the same bytes.
//!
//! Build a page block by block with [`ReportPage`], then [`ReportPage::write`]
//! it (atomically). Figures already written to disk as SVG files can be
//! added by path ([`ReportPage::figure_svg_file`]): they are read one at a
//! time when the page is written, so a page with many large figures needs
//! the memory of one figure, not of all of them. Tables too long for the
//! page can be given by their first rows ([`ReportPage::table_head`]).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::animation::{Animation, PLAYER, player_hash};
use crate::atomic::write_atomic;
use crate::error::{Error, Result};
use crate::polar::PolarPlot;
use crate::render::format_number;
use crate::table::{Table, Value};
use crate::timeseries::TimeSeriesPlot;

/// Escapes text for HTML element content and attribute values.
pub fn escape_html(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + text.len() / 8);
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

/// Standard base64 (RFC 4648, with padding), for `data:` URIs.
pub fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            chunk.get(1).copied().unwrap_or(0),
            chunk.get(2).copied().unwrap_or(0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(ALPHABET[((n >> (18 - 6 * k)) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// One number or text of the summary block.
#[derive(Debug, Clone, PartialEq)]
pub struct SummaryItem {
    /// What it is, e.g. "Operability index, bridge".
    pub label: String,
    /// The value as shown.
    pub value: String,
    /// Unit, e.g. "%"; may be empty.
    pub unit: String,
}

impl SummaryItem {
    /// A number shown with 4 significant digits.
    pub fn number(label: impl Into<String>, value: f64, unit: impl Into<String>) -> Self {
        Self {
            label: label.into(),
            value: format_number(value, 4),
            unit: unit.into(),
        }
    }

    /// A text value.
    pub fn text(label: impl Into<String>, value: impl Into<String>) -> Self {
        Self {
            label: label.into(),
            value: value.into(),
            unit: String::new(),
        }
    }
}

/// A report page under construction: a title, then blocks in order.
#[derive(Debug, Clone, Default)]
pub struct ReportPage {
    title: String,
    subtitle: String,
    /// (anchor id, heading text) of each section, for the contents list.
    sections: Vec<(String, String)>,
    /// The body before the last figure read from a file, in order.
    pieces: Vec<Piece>,
    /// The markup after the last piece.
    body: String,
    figures: usize,
    /// The page holds an animation (and so the player script).
    animated: bool,
}

/// A finished part of a page's body.
#[derive(Debug, Clone)]
enum Piece {
    /// Markup, as written.
    Markup(String),
    /// An SVG figure inlined from a file when the page is rendered.
    SvgFile {
        /// The caption (not yet escaped).
        caption: String,
        /// The SVG file.
        path: PathBuf,
        /// The figure's number.
        number: usize,
    },
}

const STYLE: &str = "\
:root{--fg:#1d2330;--muted:#5b6475;--line:#d5d9e0;--band:#f4f6f9;--accent:#1f5fa8}\
*{box-sizing:border-box}\
body{margin:0;font:15px/1.45 \"DejaVu Sans\",\"Segoe UI\",Helvetica,Arial,sans-serif;color:var(--fg);background:#fff}\
header{padding:22px 32px 14px;border-bottom:3px solid var(--accent);background:var(--band)}\
h1{margin:0;font-size:26px}\
.subtitle{margin:4px 0 0;color:var(--muted)}\
nav{padding:10px 32px;border-bottom:1px solid var(--line)}\
nav ul{margin:0;padding:0;list-style:none;display:flex;flex-wrap:wrap;gap:4px 22px}\
nav a{color:var(--accent);text-decoration:none}\
main{padding:8px 32px 32px;max-width:1500px}\
h2{margin:28px 0 10px;padding-bottom:4px;border-bottom:1px solid var(--line);font-size:20px}\
h3{margin:18px 0 8px;font-size:16px}\
p{max-width:900px}\
table{border-collapse:collapse;margin:6px 0 4px;font-size:13.5px}\
caption{caption-side:top;text-align:left;font-weight:bold;padding:4px 0}\
th,td{border:1px solid var(--line);padding:3px 9px;text-align:left;vertical-align:top}\
th{background:var(--band)}\
tbody tr:nth-child(even){background:#fafbfc}\
td.num{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}\
td.null{color:var(--muted);text-align:center}\
td.more{color:var(--muted);font-style:italic}\
.table-wrap{overflow:auto;max-height:640px;max-width:100%;margin-bottom:14px}\
dl.kv{display:grid;grid-template-columns:max-content 1fr;gap:3px 18px;margin:6px 0 14px}\
dl.kv dt{font-weight:bold}\
dl.kv dd{margin:0;font-family:\"DejaVu Sans Mono\",monospace;white-space:pre-wrap}\
pre{background:var(--band);border:1px solid var(--line);padding:10px 14px;overflow:auto;max-height:520px;font:13px/1.4 \"DejaVu Sans Mono\",monospace}\
.summary{display:flex;flex-wrap:wrap;gap:12px;margin:8px 0 16px}\
.summary>div{border:1px solid var(--line);border-radius:6px;padding:8px 14px;background:var(--band);min-width:170px}\
.summary .label{color:var(--muted);font-size:13px}\
.summary .value{font-size:22px;font-weight:bold}\
.summary .unit{font-size:14px;color:var(--muted);margin-left:4px}\
.figures{display:flex;flex-wrap:wrap;gap:18px}\
figure{margin:8px 0;flex:0 1 580px;max-width:100%}\
figure svg,figure img{width:100%;height:auto;border:1px solid var(--line)}\
figcaption{color:var(--muted);font-size:13.5px;margin-top:4px}\
figure.anim{flex:1 1 900px;max-width:1000px}\
.anim-title{font-weight:bold;margin:0 0 4px}\
svg.anim-view{width:100%;height:auto;max-height:620px;border:1px solid var(--line);background:#fbfcfe}\
svg.anim-view .alert{fill:#d62728;stroke:#d62728}\
.anim-controls{display:flex;flex-wrap:wrap;align-items:center;gap:6px 14px;margin:6px 0;font-size:13.5px}\
.anim-controls button{min-width:70px}\
.anim-seek{flex:1 1 260px}\
.anim-frame,.anim-time{font-variant-numeric:tabular-nums}\
.anim-readouts{display:flex;flex-wrap:wrap;gap:4px 16px;margin:2px 0;font-size:13.5px;font-variant-numeric:tabular-nums}\
ul.anim-legend{list-style:none;margin:2px 0;padding:0;display:flex;flex-wrap:wrap;gap:4px 16px;font-size:13px}\
ul.anim-legend .swatch{display:inline-block;width:14px;height:10px;margin-right:5px;border:1px solid #999}\
details{margin:6px 0 14px}\
details>summary{cursor:pointer;color:var(--accent);font-weight:bold;padding:3px 0}\
footer{padding:12px 32px;color:var(--muted);font-size:12px;border-top:1px solid var(--line)}";

/// Checks that an SVG document is a plain image: an `<svg` root, no script,
/// no foreign object, no reference outside the document.
fn check_svg(caption: &str, svg: &str) -> Result<String> {
    let bad = |reason: &str| Error::BadFigure {
        caption: caption.to_string(),
        reason: reason.to_string(),
    };
    let mut s = svg.trim_start();
    if s.starts_with("<?xml") {
        s = s.find("?>").map_or("", |i| s[i + 2..].trim_start());
    }
    if !s.starts_with("<svg") {
        return Err(bad("not an SVG document (no <svg root)"));
    }
    let lower = s.to_ascii_lowercase();
    if lower.contains("<script") || lower.contains("<foreignobject") {
        return Err(bad("holds a script or a foreign object"));
    }
    let stripped = lower
        .replace("xmlns=\"http://www.w3.org/2000/svg\"", "")
        .replace("xmlns:xlink=\"http://www.w3.org/1999/xlink\"", "");
    if stripped.contains("://") {
        return Err(bad("refers to an external resource"));
    }
    if has_event_handler(&lower) {
        return Err(bad("holds an event handler attribute (on...=)"));
    }
    Ok(s.to_string())
}

/// Whether `markup` holds an attribute like ` onload=` (whitespace, `on`,
/// letters, `=`).
fn has_event_handler(markup: &str) -> bool {
    let b = markup.as_bytes();
    (0..b.len().saturating_sub(3)).any(|i| {
        if !(b[i].is_ascii_whitespace() && b[i + 1] == b'o' && b[i + 2] == b'n') {
            return false;
        }
        let mut j = i + 3;
        while j < b.len() && b[j].is_ascii_alphabetic() {
            j += 1;
        }
        j > i + 3 && j < b.len() && b[j] == b'='
    })
}

impl ReportPage {
    /// An empty page with a title (shown as the heading and in the browser's
    /// title bar).
    pub fn new(title: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            ..Self::default()
        }
    }

    /// The line under the title (e.g. study file, `mii` version, date).
    pub fn subtitle(&mut self, text: impl Into<String>) -> &mut Self {
        self.subtitle = text.into();
        self
    }

    /// Starts a section (a heading, listed in the contents).
    pub fn section(&mut self, heading: &str) -> &mut Self {
        let id = format!("sec-{}", self.sections.len() + 1);
        let _ = writeln!(self.body, "<h2 id=\"{id}\">{}</h2>", escape_html(heading));
        self.sections.push((id, heading.to_string()));
        self
    }

    /// A sub-heading within a section.
    pub fn subheading(&mut self, text: &str) -> &mut Self {
        let _ = writeln!(self.body, "<h3>{}</h3>", escape_html(text));
        self
    }

    /// A paragraph of plain text.
    pub fn paragraph(&mut self, text: &str) -> &mut Self {
        let _ = writeln!(self.body, "<p>{}</p>", escape_html(text));
        self
    }

    /// A list of inputs as key / value pairs (values shown verbatim, in a
    /// monospace font).
    pub fn key_values<K: AsRef<str>, V: AsRef<str>>(
        &mut self,
        caption: &str,
        pairs: &[(K, V)],
    ) -> &mut Self {
        if !caption.is_empty() {
            self.subheading(caption);
        }
        self.body.push_str("<dl class=\"kv\">\n");
        for (k, v) in pairs {
            let _ = writeln!(
                self.body,
                "<dt>{}</dt><dd>{}</dd>",
                escape_html(k.as_ref()),
                escape_html(v.as_ref())
            );
        }
        self.body.push_str("</dl>\n");
        self
    }

    /// A pre-formatted text block, e.g. the study's TOML as read.
    pub fn code_block(&mut self, caption: &str, text: &str) -> &mut Self {
        if !caption.is_empty() {
            self.subheading(caption);
        }
        let _ = writeln!(self.body, "<pre>{}</pre>", escape_html(text));
        self
    }

    /// A row of headline numbers.
    pub fn summary(&mut self, caption: &str, items: &[SummaryItem]) -> &mut Self {
        if !caption.is_empty() {
            self.subheading(caption);
        }
        self.body.push_str("<div class=\"summary\">\n");
        for it in items {
            let unit = if it.unit.is_empty() {
                String::new()
            } else {
                format!("<span class=\"unit\">{}</span>", escape_html(&it.unit))
            };
            let _ = writeln!(
                self.body,
                "<div><div class=\"label\">{}</div><div class=\"value\">{}{unit}</div></div>",
                escape_html(&it.label),
                escape_html(&it.value)
            );
        }
        self.body.push_str("</div>\n");
        self
    }

    /// A table; with `max_rows`, only the first rows are shown and a last row
    /// says how many were left out (the full table is in its CSV/Parquet).
    pub fn table(&mut self, caption: &str, table: &Table, max_rows: Option<usize>) -> &mut Self {
        let shown = max_rows.map_or(table.n_rows(), |m| m.min(table.n_rows()));
        self.table_rows(caption, table, shown, table.n_rows())
    }

    /// The first rows of a table of `total_rows` rows, for tables too long
    /// to hold in memory: every row of `head` is shown and, when
    /// `total_rows` is larger, a last row says how many were left out (the
    /// full table is in its CSV/Parquet). The same markup as
    /// [`table`](Self::table) of the whole table with `max_rows = head.n_rows()`.
    pub fn table_head(&mut self, caption: &str, head: &Table, total_rows: usize) -> &mut Self {
        self.table_rows(caption, head, head.n_rows(), total_rows.max(head.n_rows()))
    }

    /// The first `shown` rows of `table`, and a note when `total` is more.
    fn table_rows(
        &mut self,
        caption: &str,
        table: &Table,
        shown: usize,
        total: usize,
    ) -> &mut Self {
        self.body.push_str("<div class=\"table-wrap\"><table>\n");
        if !caption.is_empty() {
            let _ = writeln!(self.body, "<caption>{}</caption>", escape_html(caption));
        }
        self.body.push_str("<thead><tr>");
        for c in table.columns() {
            let _ = write!(self.body, "<th>{}</th>", escape_html(c.name()));
        }
        self.body.push_str("</tr></thead>\n<tbody>\n");
        for r in 0..shown {
            self.body.push_str("<tr>");
            for v in table.row(r) {
                let (class, text) = match v {
                    Value::Null => ("null", "—".to_string()),
                    Value::F64(x) => ("num", format_number(x, 4)),
                    Value::I64(x) => ("num", x.to_string()),
                    Value::U64(x) => ("num", x.to_string()),
                    Value::Bool(x) => ("", x.to_string()),
                    Value::Str(s) => ("", escape_html(s)),
                };
                if class.is_empty() {
                    let _ = write!(self.body, "<td>{text}</td>");
                } else {
                    let _ = write!(self.body, "<td class=\"{class}\">{text}</td>");
                }
            }
            self.body.push_str("</tr>\n");
        }
        if shown < total {
            let _ = writeln!(
                self.body,
                "<tr><td class=\"more\" colspan=\"{}\">… {} more rows not shown ({} in all)</td></tr>",
                table.n_columns().max(1),
                total - shown,
                total
            );
        }
        self.body.push_str("</tbody></table></div>\n");
        self
    }

    /// Opens a collapsible block (`<details>`, closed) whose one-line
    /// summary is `summary`; close it with [`end_details`](Self::end_details).
    pub fn begin_details(&mut self, summary: &str) -> &mut Self {
        let _ = writeln!(
            self.body,
            "<details><summary>{}</summary>",
            escape_html(summary)
        );
        self
    }

    /// Closes a collapsible block.
    pub fn end_details(&mut self) -> &mut Self {
        self.body.push_str("</details>\n");
        self
    }

    /// Opens a row of figures (side by side when the window is wide enough);
    /// close it with [`end_figures`](Self::end_figures).
    pub fn begin_figures(&mut self) -> &mut Self {
        self.body.push_str("<div class=\"figures\">\n");
        self
    }

    /// Closes a row of figures.
    pub fn end_figures(&mut self) -> &mut Self {
        self.body.push_str("</div>\n");
        self
    }

    /// An SVG figure, inlined; refused if it is not a plain image.
    pub fn figure_svg(&mut self, caption: &str, svg: &str) -> Result<&mut Self> {
        let svg = check_svg(caption, svg)?;
        self.figures += 1;
        self.body
            .push_str(&svg_figure_markup(caption, &svg, self.figures));
        Ok(self)
    }

    /// An SVG figure read from `path`, inlined when the page is rendered or
    /// written (so the page holds only the path until then). The file is
    /// read and checked now, and again when the page is written: refused if
    /// it cannot be read or is not a plain image, then or later.
    pub fn figure_svg_file(&mut self, caption: &str, path: &Path) -> Result<&mut Self> {
        read_svg_file(caption, path)?;
        self.figures += 1;
        self.pieces
            .push(Piece::Markup(std::mem::take(&mut self.body)));
        self.pieces.push(Piece::SvgFile {
            caption: caption.to_string(),
            path: path.to_path_buf(),
            number: self.figures,
        });
        Ok(self)
    }

    /// A PNG figure, embedded as a base64 `data:` URI; refused if the bytes
    /// are not a PNG.
    pub fn figure_png(&mut self, caption: &str, png: &[u8]) -> Result<&mut Self> {
        if !png.starts_with(b"\x89PNG\r\n\x1a\n") {
            return Err(Error::BadFigure {
                caption: caption.to_string(),
                reason: "not a PNG image (bad signature)".into(),
            });
        }
        self.figures += 1;
        let _ = writeln!(
            self.body,
            "<figure id=\"fig-{n}\"><img alt=\"{alt}\" src=\"data:image/png;base64,{}\">\n<figcaption>Figure {n}. {alt}</figcaption></figure>",
            base64(png),
            alt = escape_html(caption),
            n = self.figures
        );
        Ok(self)
    }

    /// A polar plot, inlined as SVG.
    pub fn polar(&mut self, caption: &str, plot: &PolarPlot) -> Result<&mut Self> {
        let svg = plot.render_svg()?;
        self.figure_svg(caption, &svg)
    }

    /// An animation (its SVG, controls and frames), played by the page's
    /// one inline script.
    pub fn animation(&mut self, caption: &str, animation: &Animation) -> &mut Self {
        self.figures += 1;
        self.animated = true;
        self.body.push_str(&animation.markup(caption, self.figures));
        self
    }

    /// A time-series plot, inlined as SVG.
    pub fn time_series(&mut self, caption: &str, plot: &TimeSeriesPlot) -> Result<&mut Self> {
        let svg = plot.render_svg()?;
        self.figure_svg(caption, &svg)
    }

    /// The whole page. Fails only when a figure given by file
    /// ([`figure_svg_file`](Self::figure_svg_file)) can no longer be read
    /// or is no longer a plain image.
    pub fn render(&self) -> Result<String> {
        let mut out = Vec::with_capacity(self.body.len() + 8192);
        self.write_to(&mut out, Path::new("report.html"))?;
        // Everything written is UTF-8: strings, and figures read as text.
        String::from_utf8(out).map_err(|e| Error::Invalid(format!("report is not UTF-8: {e}")))
    }

    /// Writes the page to `path`, atomically, streaming figures given by
    /// file one at a time.
    pub fn write(&self, path: &Path) -> Result<()> {
        write_atomic(path, |w| self.write_to(w, path))
    }

    /// Writes the page to `w`; `path` names the page in errors.
    fn write_to(&self, w: &mut impl std::io::Write, path: &Path) -> Result<()> {
        let io = |source: std::io::Error| Error::Io {
            action: "write",
            path: path.to_path_buf(),
            source,
        };
        let mut head = String::with_capacity(8192);
        let title = escape_html(&self.title);
        head.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
        let script_src = if self.animated {
            format!(" script-src {};", player_hash())
        } else {
            String::new()
        };
        let _ = writeln!(
            head,
            "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none';{script_src} \
             style-src 'unsafe-inline'; img-src data:\">"
        );
        head.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n");
        let _ = writeln!(head, "<title>{title}</title>");
        let _ = writeln!(head, "<style>{STYLE}</style>\n</head>\n<body>");
        let _ = writeln!(head, "<header><h1>{title}</h1>");
        if !self.subtitle.is_empty() {
            let _ = writeln!(
                head,
                "<p class=\"subtitle\">{}</p>",
                escape_html(&self.subtitle)
            );
        }
        head.push_str("</header>\n");
        if !self.sections.is_empty() {
            head.push_str("<nav><ul>\n");
            for (id, heading) in &self.sections {
                let _ = writeln!(
                    head,
                    "<li><a href=\"#{id}\">{}</a></li>",
                    escape_html(heading)
                );
            }
            head.push_str("</ul></nav>\n");
        }
        head.push_str("<main>\n");
        w.write_all(head.as_bytes()).map_err(io)?;
        for piece in &self.pieces {
            match piece {
                Piece::Markup(m) => w.write_all(m.as_bytes()).map_err(io)?,
                Piece::SvgFile {
                    caption,
                    path,
                    number,
                } => {
                    let svg = read_svg_file(caption, path)?;
                    w.write_all(svg_figure_markup(caption, &svg, *number).as_bytes())
                        .map_err(io)?;
                }
            }
        }
        w.write_all(self.body.as_bytes()).map_err(io)?;
        if self.animated {
            w.write_all(format!("<script>{PLAYER}</script>\n").as_bytes())
                .map_err(io)?;
        }
        let foot = format!(
            "</main>\n<footer>Generated by mii (reports {}).</footer>\n</body>\n</html>\n",
            env!("CARGO_PKG_VERSION")
        );
        w.write_all(foot.as_bytes()).map_err(io)
    }
}

/// The markup of SVG figure `n` (its SVG already checked).
fn svg_figure_markup(caption: &str, svg: &str, n: usize) -> String {
    format!(
        "<figure id=\"fig-{n}\">\n{svg}\n<figcaption>Figure {n}. {}</figcaption></figure>\n",
        escape_html(caption)
    )
}

/// Reads and checks an SVG figure file.
fn read_svg_file(caption: &str, path: &Path) -> Result<String> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
        action: "read figure",
        path: path.to_path_buf(),
        source,
    })?;
    check_svg(caption, &text)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table::Column;

    #[test]
    fn escaping_covers_the_five_characters() {
        assert_eq!(
            escape_html("<a href=\"x\">Tom & 'Jerry'</a>"),
            "&lt;a href=&quot;x&quot;&gt;Tom &amp; &#39;Jerry&#39;&lt;/a&gt;"
        );
        assert_eq!(escape_html("μ = 180°"), "μ = 180°");
    }

    #[test]
    fn base64_matches_rfc4648_vectors() {
        for (input, expected) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(input.as_bytes()), expected, "{input}");
        }
        assert_eq!(base64(&[0xff, 0xfe, 0xfd]), "//79");
    }

    #[test]
    fn inputs_and_tables_are_escaped() {
        let t = Table::new(vec![
            Column::str("station", vec!["<bridge>", "deck & hold"]),
            Column::f64_nullable("hs_m", vec![Some(3.25), None]),
        ])
        .unwrap();
        let mut page = ReportPage::new("Study <x>");
        page.section("Inputs")
            .code_block("study.toml", "[ship]\nname = \"<script>alert(1)</script>\"")
            .key_values("", &[("a<b", "c&d")])
            .section("Operability")
            .table("Operability & limits", &t, None);
        let html = page.render().unwrap();
        assert!(!html.contains("<script"));
        assert!(html.contains("&lt;script&gt;alert(1)&lt;/script&gt;"));
        assert!(html.contains("<title>Study &lt;x&gt;</title>"));
        assert!(html.contains("<td>&lt;bridge&gt;</td>"));
        assert!(html.contains("<td class=\"num\">3.25</td>"));
        assert!(html.contains("<td class=\"null\">—</td>"));
        assert!(html.contains("<dt>a&lt;b</dt><dd>c&amp;d</dd>"));
        assert!(html.contains("<a href=\"#sec-2\">Operability</a>"));
    }

    #[test]
    fn an_animated_page_allows_exactly_its_player() {
        use crate::animation::{AnimShape, Animation, ShapeKind};
        use crate::render::Rgb;
        let still = ReportPage::new("p").render().unwrap();
        assert!(!still.contains("<script"));
        assert!(still.contains("content=\"default-src 'none'; style-src"));
        let a = Animation::new(
            "deck",
            vec![0.0, 1.0],
            vec![AnimShape {
                label: "deck".into(),
                kind: ShapeKind::Line,
                colour: Rgb(0, 0, 0),
                frames: vec![vec![(0.0, 0.0), (1.0, 0.0)], vec![(0.0, 0.1), (1.0, -0.1)]],
                alert: vec![],
            }],
        )
        .unwrap();
        let mut page = ReportPage::new("p");
        page.animation("first", &a).animation("second", &a);
        let html = page.render().unwrap();
        // One player for both, allowed by its hash and nothing else.
        assert_eq!(
            html.matches(&format!("<script>{PLAYER}</script>")).count(),
            1
        );
        assert_eq!(
            html.matches("<script").count(),
            3,
            "the player and two data blocks"
        );
        assert_eq!(
            html.matches("<script type=\"application/json\" class=\"anim-data\">")
                .count(),
            2
        );
        assert!(html.contains(&format!(
            "content=\"default-src 'none'; script-src {}; style-src",
            player_hash()
        )));
        assert!(html.contains("Figure 2. second"));
    }

    #[test]
    fn long_tables_are_cut_with_a_note() {
        let t = Table::new(vec![Column::u64("case", (0..50).collect())]).unwrap();
        let mut page = ReportPage::new("p");
        page.table("cases", &t, Some(10));
        let html = page.render().unwrap();
        assert_eq!(html.matches("<td class=\"num\">").count(), 10);
        assert!(html.contains("40 more rows not shown (50 in all)"));
    }

    #[test]
    fn figures_are_checked() {
        let mut page = ReportPage::new("p");
        let ok =
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"10\" height=\"10\"><rect/></svg>";
        page.figure_svg("ok", ok).unwrap();
        for bad in [
            "<html></html>",
            "<svg><script>x()</script></svg>",
            "<svg><image href=\"https://example.invalid/x.png\"/></svg>",
            "<svg><foreignObject></foreignObject></svg>",
            "<svg onload=\"x()\"><rect/></svg>",
        ] {
            assert!(page.figure_svg("bad", bad).is_err(), "{bad}");
        }
        assert!(page.figure_png("bad", b"GIF89a").is_err());
        let png = crate::render::encode_png(&[0, 0, 0], 1, 1).unwrap();
        page.figure_png("dot", &png).unwrap();
        let html = page.render().unwrap();
        assert!(html.contains("data:image/png;base64,iVBORw0KGgo"));
        assert!(html.contains("Figure 2. dot"));
    }

    #[test]
    fn the_head_of_a_table_reads_as_the_table_cut() {
        let all = Table::new(vec![Column::u64("case", (0..50).collect())]).unwrap();
        let head = Table::new(vec![Column::u64("case", (0..10).collect())]).unwrap();
        let mut cut = ReportPage::new("p");
        cut.table("cases", &all, Some(10));
        let mut by_head = ReportPage::new("p");
        by_head.table_head("cases", &head, 50);
        let html = by_head.render().unwrap();
        assert_eq!(html, cut.render().unwrap());
        assert!(html.contains("40 more rows not shown (50 in all)"));
        // A head that is the whole table has no note.
        let mut whole = ReportPage::new("p");
        whole.table_head("cases", &head, 10);
        assert!(!whole.render().unwrap().contains("more rows"));
    }

    #[test]
    fn figures_from_files_are_inlined_when_written() {
        let dir = tempfile::tempdir().unwrap();
        let svg = |fill: &str| {
            format!(
                "<?xml version=\"1.0\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" \
                 width=\"10\" height=\"10\"><rect fill=\"{fill}\"/></svg>"
            )
        };
        let (a, b) = (dir.path().join("a.svg"), dir.path().join("b.svg"));
        std::fs::write(&a, svg("red")).unwrap();
        std::fs::write(&b, svg("blue")).unwrap();
        // Figures by file and in memory, interleaved with other blocks, give
        // the same page as the same figures given as text.
        let mut by_file = ReportPage::new("p");
        by_file.section("Polars").begin_figures();
        by_file.figure_svg_file("first", &a).unwrap();
        by_file.figure_svg("second", &svg("green")).unwrap();
        by_file.figure_svg_file("third & last", &b).unwrap();
        by_file.end_figures().section("Inputs").paragraph("after");
        let mut in_memory = ReportPage::new("p");
        in_memory.section("Polars").begin_figures();
        in_memory.figure_svg("first", &svg("red")).unwrap();
        in_memory.figure_svg("second", &svg("green")).unwrap();
        in_memory.figure_svg("third & last", &svg("blue")).unwrap();
        in_memory.end_figures().section("Inputs").paragraph("after");
        let html = by_file.render().unwrap();
        assert_eq!(html, in_memory.render().unwrap());
        assert!(html.contains("Figure 3. third &amp; last"));
        assert!(!html.contains("<?xml"), "the XML prologue is dropped");
        let out = dir.path().join("report.html");
        by_file.write(&out).unwrap();
        assert_eq!(std::fs::read_to_string(&out).unwrap(), html);

        // Refused when added: a missing file, a file that is not a plain image.
        assert!(
            by_file
                .figure_svg_file("gone", &dir.path().join("x.svg"))
                .is_err()
        );
        let bad = dir.path().join("bad.svg");
        std::fs::write(&bad, "<svg><script>x()</script></svg>").unwrap();
        assert!(by_file.figure_svg_file("bad", &bad).is_err());
        // Refused when written: a file changed into a bad one meanwhile; the
        // earlier page is left as it was.
        std::fs::write(&b, "<html></html>").unwrap();
        assert!(by_file.render().is_err());
        assert!(by_file.write(&out).is_err());
        assert_eq!(std::fs::read_to_string(&out).unwrap(), html);
    }
}
