//! Self-contained HTML pages: a package's `report.html` and a
//! comparison's `index.html`.
//!
//! A page is one file that reads the same offline, from a mail attachment
//! or an archive years later: styles inline, plots as inline SVG, no
//! scripts, no fonts or images fetched. The Content-Security-Policy
//! written into every page makes the browser refuse (and report) any
//! request a page might still try, so "no external request" is enforced
//! by the reader's browser, not just by our care.

use std::fmt::Write;

/// The policy every page carries: nothing may be loaded from anywhere;
/// inline styles and `data:` images only.
pub const CONTENT_SECURITY_POLICY: &str = "default-src 'none'; style-src 'unsafe-inline'; img-src data:";

const STYLE: &str = "body{font-family:system-ui,-apple-system,'Segoe UI',Roboto,sans-serif;margin:2rem auto;max-width:72rem;padding:0 1rem;color:#1d2733;line-height:1.45}\
h1{font-size:1.6rem;margin-bottom:.2rem}h2{font-size:1.25rem;margin-top:2rem;border-bottom:1px solid #d5dbe2;padding-bottom:.2rem}\
table{border-collapse:collapse;margin:.6rem 0;font-size:.92rem}th,td{border:1px solid #d5dbe2;padding:.25rem .6rem;text-align:left;vertical-align:top}\
th{background:#f1f4f7}td.num{text-align:right;font-variant-numeric:tabular-nums}code{font-size:.88em}code.path{word-break:break-all}.nowrap{white-space:nowrap}\
figure{margin:1rem 0}figure svg{max-width:100%;height:auto}figcaption{font-size:.88rem;color:#55606c}\
.note{color:#55606c;font-size:.9rem}.warn{background:#fff6e0;border-left:4px solid #e0a800;padding:.4rem .8rem;white-space:pre-wrap}\
pre{background:#f6f8fa;border:1px solid #d5dbe2;padding:.5rem .8rem;overflow-x:auto;font-size:.85rem}summary{cursor:pointer;margin:.4rem 0}";

/// Escapes text for HTML element content and attribute values.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            _ => out.push(c),
        }
    }
    out
}

/// One table cell: text (escaped) or a number (right-aligned).
#[derive(Debug, Clone)]
pub enum Cell {
    Text(String),
    Num(String),
    /// Markup the caller built from escaped parts (e.g. `<code>`).
    Html(String),
}

impl Cell {
    /// Text set as code (a key, a path), escaped.
    pub fn code(text: &str) -> Cell {
        Cell::Html(format!("<code>{}</code>", escape(text)))
    }

    /// A digest: code that may wrap only between groups of 16 digits, so
    /// a 64-digit sha256 neither widens its table past the page nor
    /// breaks at a random digit.
    pub fn hash(text: &str) -> Cell {
        let chars: Vec<char> = text.chars().collect();
        let groups: Vec<String> = chars.chunks(16).map(|g| escape(&g.iter().collect::<String>())).collect();
        Cell::Html(format!("<code class=\"hash\">{}</code>", groups.join("<wbr>")))
    }

    /// A file path: code that may wrap anywhere (paths have no good
    /// break points and can be long).
    pub fn path(text: &str) -> Cell {
        Cell::Html(format!("<code class=\"path\">{}</code>", escape(text)))
    }

    /// Text that must stay on one line (a short phrase with a number).
    pub fn nowrap(text: &str) -> Cell {
        Cell::Html(format!("<span class=\"nowrap\">{}</span>", escape(text)))
    }

    fn render(&self, out: &mut String) {
        match self {
            Cell::Text(t) => {
                let _ = write!(out, "<td>{}</td>", escape(t));
            }
            Cell::Num(t) => {
                let _ = write!(out, "<td class=\"num\">{}</td>", escape(t));
            }
            Cell::Html(h) => {
                let _ = write!(out, "<td>{h}</td>");
            }
        }
    }
}

/// A page being built, section by section.
#[derive(Debug, Clone)]
pub struct Page {
    title: String,
    body: String,
}

impl Page {
    pub fn new(title: &str) -> Self {
        Self { title: title.to_string(), body: String::new() }
    }

    pub fn h1(&mut self, text: &str) -> &mut Self {
        let _ = writeln!(self.body, "<h1>{}</h1>", escape(text));
        self
    }

    pub fn h2(&mut self, text: &str) -> &mut Self {
        let _ = writeln!(self.body, "<h2>{}</h2>", escape(text));
        self
    }

    /// A paragraph of plain text; `class` e.g. `"note"` or `"warn"`.
    pub fn p(&mut self, text: &str, class: Option<&str>) -> &mut Self {
        match class {
            Some(c) => {
                let _ = writeln!(self.body, "<p class=\"{}\">{}</p>", escape(c), escape(text));
            }
            None => {
                let _ = writeln!(self.body, "<p>{}</p>", escape(text));
            }
        }
        self
    }

    /// A table with a header row; every row should have `headers.len()` cells.
    pub fn table(&mut self, headers: &[&str], rows: &[Vec<Cell>]) -> &mut Self {
        self.body.push_str("<table>\n<thead><tr>");
        for h in headers {
            let _ = write!(self.body, "<th>{}</th>", escape(h));
        }
        self.body.push_str("</tr></thead>\n<tbody>\n");
        for row in rows {
            self.body.push_str("<tr>");
            for cell in row {
                cell.render(&mut self.body);
            }
            self.body.push_str("</tr>\n");
        }
        self.body.push_str("</tbody>\n</table>\n");
        self
    }

    /// An SVG document inlined as a figure (its XML prolog dropped: it is
    /// not allowed inside HTML).
    pub fn svg_figure(&mut self, svg: &str, caption: &str) -> &mut Self {
        let start = svg.find("<svg").unwrap_or(0);
        let _ = writeln!(self.body, "<figure>\n{}\n<figcaption>{}</figcaption>\n</figure>", svg[start..].trim_end(), escape(caption));
        self
    }

    /// Preformatted text (a command, a YAML file), escaped.
    pub fn pre(&mut self, text: &str) -> &mut Self {
        let _ = writeln!(self.body, "<pre>{}</pre>", escape(text));
        self
    }

    /// Preformatted text folded under a one-line summary; it opens with a
    /// click and needs no script.
    pub fn details(&mut self, summary: &str, text: &str) -> &mut Self {
        let _ = writeln!(self.body, "<details>\n<summary>{}</summary>\n<pre>{}</pre>\n</details>", escape(summary), escape(text));
        self
    }

    /// Markup the caller built itself from [`escape`]d parts.
    pub fn raw(&mut self, html: &str) -> &mut Self {
        self.body.push_str(html);
        self
    }

    /// The finished document.
    pub fn finish(&self) -> String {
        format!(
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
             <meta http-equiv=\"Content-Security-Policy\" content=\"{CONTENT_SECURITY_POLICY}\">\n\
             <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
             <title>{}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n{}</body>\n</html>\n",
            escape(&self.title),
            self.body
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_is_escaped_everywhere() {
        let mut page = Page::new("a<b");
        page.h1("<script>").p("x & y", Some("warn")).table(&["k\""], &[vec![Cell::Text("</td>".into())]]);
        let html = page.finish();
        assert!(html.contains("<title>a&lt;b</title>"));
        assert!(html.contains("<h1>&lt;script&gt;</h1>"));
        assert!(html.contains("<p class=\"warn\">x &amp; y</p>"));
        assert!(html.contains("<th>k&quot;</th>"));
        assert!(html.contains("<td>&lt;/td&gt;</td>"));
        assert!(!html.contains("<script>"));
    }

    #[test]
    fn a_digest_wraps_only_between_groups() {
        let Cell::Html(h) = Cell::hash(&"ab".repeat(20)) else { panic!("a hash is markup") };
        assert_eq!(h, format!("<code class=\"hash\">{0}<wbr>{0}<wbr>abababab</code>", "ab".repeat(8)));
        let Cell::Html(h) = Cell::hash("<x>") else { panic!("a hash is markup") };
        assert_eq!(h, "<code class=\"hash\">&lt;x&gt;</code>");
    }

    #[test]
    fn an_svg_loses_its_prolog() {
        let mut page = Page::new("t");
        page.svg_figure("<?xml version=\"1.0\"?>\n<svg width=\"1\"></svg>\n", "cap");
        let html = page.finish();
        assert!(!html.contains("<?xml"));
        assert!(html.contains("<figure>\n<svg width=\"1\"></svg>\n<figcaption>cap</figcaption>"));
    }
}
