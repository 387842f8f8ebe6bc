//! The subset of Markdown the summaries are written in, as HTML: `#` headings, paragraphs,
//! `- ` lists, pipe tables (the line after the header row is the alignment row), `code` and
//! **bold** spans. Everything else is text, escaped.

/// `markdown` as an HTML fragment.
pub fn to_html(markdown: &str) -> String {
    let mut html = String::new();
    let lines: Vec<&str> = markdown.lines().collect();
    let mut i = 0;
    while i < lines.len() {
        let line = lines[i].trim_end();
        if line.trim().is_empty() {
            i += 1;
        } else if line.starts_with('|') {
            let start = i;
            while i < lines.len() && lines[i].trim_start().starts_with('|') {
                i += 1;
            }
            html += &table(&lines[start..i]);
        } else if let Some(level) = heading_level(line) {
            let text = line[level..].trim();
            let level = (level + 1).min(6);
            html += &format!("<h{level}>{}</h{level}>\n", inline(text));
            i += 1;
        } else if line.starts_with("- ") {
            html += "<ul>\n";
            while i < lines.len() && lines[i].starts_with("- ") {
                html += &format!("<li>{}</li>\n", inline(&lines[i][2..]));
                i += 1;
            }
            html += "</ul>\n";
        } else {
            let start = i;
            while i < lines.len() && is_paragraph_line(lines[i]) {
                i += 1;
            }
            html += &format!("<p>{}</p>\n", inline(&lines[start..i].join(" ")));
        }
    }
    html
}

/// The number of leading `#` of a heading line (`# Title`).
fn heading_level(line: &str) -> Option<usize> {
    let level = line.chars().take_while(|&c| c == '#').count();
    (level > 0 && line[level..].starts_with(' ')).then_some(level)
}

fn is_paragraph_line(line: &str) -> bool {
    let line = line.trim_end();
    !(line.trim().is_empty()
        || line.starts_with('|')
        || line.starts_with("- ")
        || heading_level(line).is_some())
}

/// A pipe table: the header row, the alignment row, the body rows.
fn table(rows: &[&str]) -> String {
    let cells = |row: &str| -> Vec<String> {
        let row = row.trim();
        let row = row.strip_prefix('|').unwrap_or(row);
        let row = row.strip_suffix('|').unwrap_or(row);
        row.split('|').map(|c| inline(c.trim())).collect()
    };
    let is_rule = |row: &str| {
        row.chars()
            .all(|c| matches!(c, '|' | '-' | ':' | ' ' | '\t'))
    };
    let mut html = String::from("<table>\n");
    let (head, body) = match rows {
        [head, rule, body @ ..] if is_rule(rule) => (Some(*head), body),
        body => (None, body),
    };
    if let Some(head) = head {
        html += "<thead><tr>";
        for c in cells(head) {
            html += &format!("<th>{c}</th>");
        }
        html += "</tr></thead>\n";
    }
    html += "<tbody>\n";
    for row in body {
        html += "<tr>";
        for c in cells(row) {
            html += &format!("<td>{c}</td>");
        }
        html += "</tr>\n";
    }
    html + "</tbody></table>\n"
}

/// Escapes `text` and renders its `code` and **bold** spans.
pub fn inline(text: &str) -> String {
    let mut html = String::new();
    for (k, part) in text.split('`').enumerate() {
        // An odd number of backticks leaves the last part outside a span.
        if k % 2 == 1 {
            html += &format!("<code>{}</code>", escape(part));
        } else {
            for (j, piece) in part.split("**").enumerate() {
                if j % 2 == 1 {
                    html += &format!("<strong>{}</strong>", escape(piece));
                } else {
                    html += &escape(piece);
                }
            }
        }
    }
    html
}

/// `text` with the characters HTML gives meaning to escaped.
pub fn escape(text: &str) -> String {
    let mut s = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '<' => s += "&lt;",
            '>' => s += "&gt;",
            '&' => s += "&amp;",
            '"' => s += "&quot;",
            _ => s.push(c),
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::to_html;

    #[test]
    fn headings_paragraphs_tables_and_spans() {
        let html = to_html(
            "# Crash\n\nPulse `a<b`: **fast**\nand long.\n\n| case | peak |\n|---|---|\n| x & y | 1.5 |\n\n- one\n- two\n",
        );
        assert_eq!(
            html,
            "<h2>Crash</h2>\n<p>Pulse <code>a&lt;b</code>: <strong>fast</strong> and long.</p>\n\
             <table>\n<thead><tr><th>case</th><th>peak</th></tr></thead>\n<tbody>\n\
             <tr><td>x &amp; y</td><td>1.5</td></tr>\n</tbody></table>\n\
             <ul>\n<li>one</li>\n<li>two</li>\n</ul>\n"
        );
    }
}
