//! The one HTML writer: every page dembench writes (the verify report, the sweeps, the bench)
//! is a [`Page`] of headings, paragraphs, tables and figures. A page loads nothing from the
//! network: the style is inline and the figures are SVG files beside it. After loading, it
//! records on `<body data-plots>` whether every figure loaded and at what size, for the browser
//! test and for anyone checking a page by script.

use std::fmt::Write;

/// Escapes text for HTML.
pub fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

const STYLE: &str = "body{font-family:sans-serif;margin:2em;max-width:1400px}\
table{border-collapse:collapse;margin:0.5em 0 1.5em}td,th{border:1px solid #ccc;padding:2px 8px;\
font-size:13px;text-align:left}th{background:#f3f3f3}.pass{color:#1a7f37}.fail{color:#cf222e;\
font-weight:bold}.error{color:#9a6700;font-weight:bold}figure{display:inline-block;margin:0.5em}\
figcaption{font-size:12px;color:#555}section{border-top:2px solid #ddd;margin-top:2em}";

const LOAD_CHECK: &str = "<script>window.addEventListener('load',function(){var imgs=Array.prototype.slice.call(document.images);\
var bad=imgs.filter(function(i){return !i.complete||i.naturalWidth===0;});\
document.body.setAttribute('data-plots',bad.length?'broken '+bad.map(function(i){return i.getAttribute('src');}).join(' '):\
'ok '+imgs.length+' '+imgs.map(function(i){return i.naturalWidth+'x'+i.naturalHeight;}).join(' '));});</script>\n";

/// One table cell: its HTML (already escaped) and an optional style or class.
pub struct Cell {
    pub html: String,
    pub attributes: String,
}

impl Cell {
    /// A cell of plain text.
    pub fn text(s: &str) -> Self {
        Cell {
            html: esc(s),
            attributes: String::new(),
        }
    }

    /// A cell of text in a class (`pass`, `fail`, `error`).
    pub fn class(s: &str, class: &str) -> Self {
        Cell {
            html: esc(s),
            attributes: format!(" class=\"{class}\""),
        }
    }

    /// A cell of text in a colour (a code's).
    pub fn coloured(s: &str, colour: &str) -> Self {
        Cell {
            html: esc(s),
            attributes: format!(" style=\"color:{colour}\""),
        }
    }

    /// A cell with a tooltip.
    pub fn titled(s: &str, title: &str) -> Self {
        Cell {
            html: esc(s),
            attributes: format!(" title=\"{}\"", esc(title)),
        }
    }

    /// A cell linking to an anchor on the page.
    pub fn link(s: &str, anchor: &str) -> Self {
        Cell {
            html: format!("<a href=\"#{}\">{}</a>", esc(anchor), esc(s)),
            attributes: String::new(),
        }
    }

    /// A cell spanning `n` columns.
    pub fn spanning(mut self, n: usize) -> Self {
        self.attributes.push_str(&format!(" colspan=\"{n}\""));
        self
    }
}

/// An HTML page under construction.
pub struct Page {
    html: String,
}

impl Page {
    /// A page with this title (also its first heading).
    pub fn new(title: &str) -> Self {
        let mut html = String::new();
        let _ = write!(
            html,
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{}</title><style>{STYLE}</style></head><body>\n<h1>{}</h1>\n",
            esc(title),
            esc(title)
        );
        Page { html }
    }

    /// A second-level heading.
    pub fn heading(&mut self, text: &str) -> &mut Self {
        let _ = writeln!(self.html, "<h2>{}</h2>", esc(text));
        self
    }

    /// A paragraph of text.
    pub fn paragraph(&mut self, text: &str) -> &mut Self {
        let _ = writeln!(self.html, "<p>{}</p>", esc(text));
        self
    }

    /// A paragraph of HTML the caller has escaped.
    pub fn html(&mut self, html: &str) -> &mut Self {
        self.html.push_str(html);
        self.html.push('\n');
        self
    }

    /// A table: header cells, then rows of cells.
    pub fn table(
        &mut self,
        header: &[&str],
        rows: impl IntoIterator<Item = Vec<Cell>>,
    ) -> &mut Self {
        self.html.push_str("<table>");
        if !header.is_empty() {
            self.html.push_str("<tr>");
            for h in header {
                let _ = write!(self.html, "<th>{}</th>", esc(h));
            }
            self.html.push_str("</tr>");
        }
        self.html.push('\n');
        for row in rows {
            self.html.push_str("<tr>");
            for c in row {
                let _ = write!(self.html, "<td{}>{}</td>", c.attributes, c.html);
            }
            self.html.push_str("</tr>\n");
        }
        self.html.push_str("</table>\n");
        self
    }

    /// A table of key–value rows, keys as header cells.
    pub fn key_values<'a>(
        &mut self,
        rows: impl IntoIterator<Item = (&'a String, &'a String)>,
    ) -> &mut Self {
        self.html.push_str("<table>");
        for (k, v) in rows {
            let _ = writeln!(self.html, "<tr><th>{}</th><td>{}</td></tr>", esc(k), esc(v));
        }
        self.html.push_str("</table>\n");
        self
    }

    /// A figure: an image file beside the page, its size and caption.
    pub fn figure(&mut self, file: &str, width: u32, height: u32, caption: &str) -> &mut Self {
        let _ = writeln!(
            self.html,
            "<figure><img src=\"{}\" width=\"{width}\" height=\"{height}\" alt=\"{}\"><figcaption>{}</figcaption></figure>",
            esc(file),
            esc(caption),
            esc(caption)
        );
        self
    }

    /// Opens a section with an anchor and a heading.
    pub fn section(&mut self, id: &str, heading: &str) -> &mut Self {
        let _ = writeln!(
            self.html,
            "<section id=\"{}\"><h2>{}</h2>",
            esc(id),
            esc(heading)
        );
        self
    }

    pub fn end_section(&mut self) -> &mut Self {
        self.html.push_str("</section>\n");
        self
    }

    /// The finished page.
    pub fn finish(mut self) -> String {
        self.html.push_str(LOAD_CHECK);
        self.html.push_str("</body></html>\n");
        self.html
    }
}
