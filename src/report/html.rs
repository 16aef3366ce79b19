//! One self-contained HTML page per campaign (`report.html`): the summary's
//! text and tables (its Markdown rendered by `pulldown-cmark`, tables
//! included) and every figure inline (the SVG markup itself, not a link),
//! so that the page opens from the folder, or as a CI artefact, with
//! nothing beside it. No script, no external style sheet, font or image.

use std::path::Path;

use super::ReportError;

/// The page's style: readable tables that scroll sideways when wide,
/// figures scaled to the page.
const STYLE: &str =
    "body{font-family:sans-serif;max-width:1200px;margin:1em auto;padding:0 1em;color:#222}\
table{border-collapse:collapse;display:block;overflow-x:auto;margin:0.5em 0}\
th,td{border:1px solid #ccc;padding:2px 6px;font-size:13px;white-space:nowrap}\
th{background:#f0f0f0}figure{margin:1em 0}figure svg{max-width:100%;height:auto}\
figcaption{font-size:13px;color:#555}code{background:#f4f4f4}";

/// Escapes text for HTML.
fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The SVG markup of a file as an inline element: its XML declaration and
/// doctype dropped, its fixed size turned into a `viewBox` so that the
/// page can scale it.
fn inline_svg(text: &str) -> String {
    let start = text.find("<svg").unwrap_or(0);
    let svg = &text[start..];
    // plotters writes `<svg width="W" height="H" viewBox="0 0 W H" ...>`;
    // a viewBox is added where there is none.
    if svg[..svg.find('>').unwrap_or(0)].contains("viewBox") {
        return svg.to_string();
    }
    let attr = |name: &str| -> Option<String> {
        let head = &svg[..svg.find('>')?];
        let k = head.find(&format!("{name}=\""))? + name.len() + 2;
        Some(head[k..k + head[k..].find('"')?].to_string())
    };
    match (attr("width"), attr("height")) {
        (Some(w), Some(h)) => svg.replacen("<svg", &format!("<svg viewBox=\"0 0 {w} {h}\""), 1),
        _ => svg.to_string(),
    }
}

/// Writes `dir/report.html`: `title`, the Markdown `markdown` rendered,
/// then each SVG file of `figures` (names in `dir`) inline under a caption
/// (a figure that cannot be read is named as missing, not an error). The
/// page is streamed into the file, one figure read at a time: a campaign
/// of 10,000 runs, whose scatter plots are about 2 MB each, holds one of
/// them, not the page.
///
/// # Errors
/// [`ReportError::Io`] as [`write_atomic`](super::write_atomic).
pub fn write_report_html(
    dir: &Path,
    title: &str,
    markdown: &str,
    figures: &[String],
) -> Result<(), ReportError> {
    use pulldown_cmark::{html, Options, Parser};
    let path = dir.join(REPORT_HTML);
    let io = || super::atomic::io_err("write", &path);
    super::write_atomic_with(&path, |w| {
        let mut body = String::new();
        html::push_html(&mut body, Parser::new_ext(markdown, Options::ENABLE_TABLES));
        write!(
            w,
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n{body}",
            escape(title)
        )
        .map_err(io())?;
        if !figures.is_empty() {
            w.write_all(b"<h2 id=\"figures\">Figures</h2>\n")
                .map_err(io())?;
        }
        for f in figures {
            let text = super::read_to_string_limited(&dir.join(f), 64 << 20);
            w.write_all(b"<figure>\n").map_err(io())?;
            match text {
                Ok(t) => w.write_all(inline_svg(&t).as_bytes()),
                Err(e) => write!(w, "<p>(missing: {})</p>", escape(&e.to_string())),
            }
            .map_err(io())?;
            write!(w, "\n<figcaption>{}</figcaption>\n</figure>\n", escape(f)).map_err(io())?;
        }
        w.write_all(b"</body>\n</html>\n").map_err(io())
    })
}

/// The page's file name.
pub const REPORT_HTML: &str = "report.html";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_fixed_size_svg_gets_a_view_box() {
        let s = inline_svg(
            "<?xml version=\"1.0\"?>\n<svg width=\"900\" height=\"600\" xmlns=\"x\"><g/></svg>",
        );
        assert!(
            s.starts_with("<svg viewBox=\"0 0 900 600\" width=\"900\""),
            "{s}"
        );
        let t = inline_svg("<svg viewBox=\"0 0 1 1\"></svg>");
        assert_eq!(t, "<svg viewBox=\"0 0 1 1\"></svg>");
    }

    #[test]
    fn the_page_holds_its_tables_and_figures() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(
            dir.path().join("a.svg"),
            "<svg width=\"2\" height=\"3\"><rect/></svg>",
        )
        .unwrap();
        write_report_html(
            dir.path(),
            "t <x>",
            "# T\n\n| a | b |\n| - | - |\n| 1 | 2 |\n",
            &["a.svg".to_string(), "gone.svg".to_string()],
        )
        .unwrap();
        let page = std::fs::read_to_string(dir.path().join(REPORT_HTML)).unwrap();
        assert!(
            page.contains("<table>") && page.contains("<td>2</td>"),
            "{page}"
        );
        assert!(page.contains("<svg viewBox=\"0 0 2 3\""), "{page}");
        assert!(page.contains("<title>t &lt;x&gt;</title>"));
        assert!(page.contains("(missing:"));
        assert!(
            !page.contains("src=") && !page.contains("<link"),
            "self-contained"
        );
    }
}
